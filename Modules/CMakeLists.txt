# Dependencies point one way: Core <- IO, Rendering, Fusion, Phantom <- Applications.
add_subdirectory(Core)
add_subdirectory(IO)
add_subdirectory(Rendering)
add_subdirectory(Fusion)
add_subdirectory(Phantom)
add_subdirectory(VTKComparison)
add_subdirectory(Registration)
add_subdirectory(Preprocessing)
