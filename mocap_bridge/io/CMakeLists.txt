# coflow_mocap_io: pose sources behind one interface (NatNet UDP client, pcap/pcapng and
# CSV replay), the NatNet UDP sender for the simulator, and `coflow mocap decode`.
# Not a core: sockets and files are allowed here.
add_library(coflow_mocap_io
  src/udp_socket.cpp
  src/natnet_udp_client.cpp
  src/natnet_udp_sender.cpp
  src/capture_reader.cpp
  src/capture_replay_source.cpp
  src/csv_replay_source.cpp
  src/mocap_decode.cpp)
add_library(coflow::mocap_io ALIAS coflow_mocap_io)
target_include_directories(coflow_mocap_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_mocap_io PUBLIC coflow::mocap_core PRIVATE coflow::warnings)
