# Issue 22: depvr in VTK applications: vtkDependentRenderingFilter (the picture of `depvr render`
# with a vtkCamera) and the itk::Image <-> vtkImageData conversions (ITK's ITKVTK module).
set(DEPVR_VTK_BRIDGE_COMPONENTS CommonCore CommonDataModel CommonExecutionModel CommonMath ImagingCore IOImage RenderingCore)
find_package(VTK 9 COMPONENTS ${DEPVR_VTK_BRIDGE_COMPONENTS})
if(VTK_FOUND)
  set(DEPVR_VTK_BRIDGE_COMPONENTS "${DEPVR_VTK_BRIDGE_COMPONENTS}" CACHE INTERNAL "VTK components of the bridge (the package config finds them)")
  depvr_add_library(VTKBridge SOURCES
    src/depvrVTKImageConversion.cxx
    src/depvrVTKCameraPose.cxx
    src/vtkDependentRenderingFilter.cxx
    )
  target_link_libraries(depvrVTKBridge PUBLIC depvrScene depvrCore ITKVTK ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS depvrVTKBridge MODULES ${VTK_LIBRARIES})
else()
  message(STATUS "VTK not found: the VTK bridge (depvr::VTKBridge) is not built")
endif()
