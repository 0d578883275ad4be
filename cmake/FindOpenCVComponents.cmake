# Finds OpenCV from Debian's per-module -dev packages (libopencv-core-dev, ...), which do
# not ship OpenCVConfig.cmake: only the meta package libopencv-dev does, and it pulls in
# Qt. Defines OpenCV::<module> imported targets for the modules asked for.
#   find_package(OpenCVComponents REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_path(OpenCVComponents_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_missing "")
foreach(_m IN LISTS OpenCVComponents_FIND_COMPONENTS)
  find_library(OpenCVComponents_${_m}_LIBRARY NAMES opencv_${_m})
  if(OpenCVComponents_${_m}_LIBRARY AND OpenCVComponents_INCLUDE_DIR)
    set(OpenCVComponents_${_m}_FOUND TRUE)
    if(NOT TARGET OpenCV::${_m})
      add_library(OpenCV::${_m} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${_m} PROPERTIES
        IMPORTED_LOCATION "${OpenCVComponents_${_m}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVComponents_INCLUDE_DIR}")
    endif()
  else()
    list(APPEND _missing ${_m})
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVComponents
  REQUIRED_VARS OpenCVComponents_INCLUDE_DIR
  HANDLE_COMPONENTS
  REASON_FAILURE_MESSAGE "install libopencv-<module>-dev for: ${_missing}")
