# Tests of the offline tools: tools/ssd (the detector's trainer and exporter) with Debian's Python,
# and the shipped model. The Python test skips (ctest SKIP_RETURN_CODE 77) where /usr/bin/python3 has
# no torch or cv2.
set(PIPEKIT_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with torch and cv2 for the tools' tests")
add_test(NAME tools.ssd_train_export
  COMMAND ${PIPEKIT_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ssd_tools_test.py -v)
set_tests_properties(tools.ssd_train_export PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 180
  ENVIRONMENT "PIPEKIT_SSD_TOOLS=${PROJECT_SOURCE_DIR}/tools/ssd;OMP_NUM_THREADS=1")
