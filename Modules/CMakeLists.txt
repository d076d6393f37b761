# Dependencies point one way (docs/architecture.md): Core <- IO, Rendering, Fusion, Phantom,
# Preprocessing, Registration, VTKComparison; Fusion, Preprocessing <- Annotation;
# IO, Rendering, Fusion, Preprocessing, Annotation <- Scene <- Applications.
add_subdirectory(Core)
add_subdirectory(IO)
add_subdirectory(Rendering)
add_subdirectory(Fusion)
add_subdirectory(Phantom)
add_subdirectory(VTKComparison)
add_subdirectory(Registration)
add_subdirectory(Preprocessing)
add_subdirectory(Annotation)
add_subdirectory(Scene)
add_subdirectory(VTKBridge)
