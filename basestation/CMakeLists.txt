# Host daemon and tools. Each subfolder is one library with one job; tools/ holds the executables.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
find_package(Eigen3 REQUIRED NO_MODULE)
foreach(part vision tracking radio daemon tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
