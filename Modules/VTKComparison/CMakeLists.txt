# depvr's yardstick: VTK's CPU ray caster on the same scene. Only `depvr bench --vtk` uses it.
find_package(VTK 9 COMPONENTS
  CommonCore CommonDataModel RenderingCore RenderingVolume RenderingVolumeOpenGL2 RenderingOpenGL2 RenderingUI
  InteractionStyle)
if(VTK_FOUND)
  add_library(depvrVTKComparison STATIC src/depvrVTKReferenceRenderer.cxx)
  target_include_directories(depvrVTKComparison PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(depvrVTKComparison PUBLIC depvrCore PRIVATE ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS depvrVTKComparison MODULES ${VTK_LIBRARIES})
  target_compile_definitions(depvrVTKComparison PUBLIC DEPVR_WITH_VTK=1)
else()
  message(STATUS "VTK not found: depvr bench --vtk is unavailable")
endif()
