# One folder per plugin; each folder builds one shared library (and the static libraries it uses).
foreach(plugin core epson gripper sim rgbd dataset cell depth localiser calibration ssd_detector experiments viewer dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt)
    add_subdirectory(${plugin})
  endif()
endforeach()
