# coflow_mcap: an MCAP writer and reader of coflow's own (mcap.dev/spec), with LZ4 and
# Zstandard chunks; pure (bytes to a sink, bytes from memory; no DDS, no clock, no files).
find_package(PkgConfig REQUIRED)
pkg_check_modules(COFLOW_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(COFLOW_ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_library(coflow_mcap src/format.cpp src/compression.cpp src/writer.cpp src/reader.cpp)
add_library(coflow::mcap ALIAS coflow_mcap)
target_include_directories(coflow_mcap PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_mcap PRIVATE PkgConfig::COFLOW_LZ4 PkgConfig::COFLOW_ZSTD coflow::warnings)
