# Generates fala/core/version_info.h on every build, so `fala --version`
# names the commit the binary was built from (rewritten only when it changes).
set(FALA_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/fala/core/version_info.h)
add_custom_target(fala_version_header ALL
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${FALA_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${FALA_VERSION_HEADER}
  COMMENT "Recording fala version and git commit")
