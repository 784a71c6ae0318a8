# coflow_security_tool: `coflow security init | issue | revoke` (CA, identities, signed
# governance and permissions) on libcrypto. The checks a participant makes of these files
# are in runtime/dds (security.cpp).
find_package(OpenSSL REQUIRED)
find_package(CLI11 REQUIRED)
add_library(coflow_security_tool src/pki.cpp src/policy.cpp src/documents.cpp src/folder.cpp src/command.cpp)
add_library(coflow::security_tool ALIAS coflow_security_tool)
target_include_directories(coflow_security_tool PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_security_tool PUBLIC OpenSSL::Crypto CLI11::CLI11
                                           PRIVATE coflow::dds coflow::config coflow::team coflow::warnings)
