# cmake -DFILE=F -DMIN_BYTES=N -P check_file_size.cmake: fails unless F has at least N bytes (a
# test's generated input is as large as the test says).
file(SIZE ${FILE} size)
if(size LESS ${MIN_BYTES})
  message(FATAL_ERROR "${FILE}: ${size} bytes, fewer than ${MIN_BYTES}")
endif()
message(STATUS "${FILE}: ${size} bytes")
