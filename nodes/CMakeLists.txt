# Built-in nodes: every nodes/<stage>/<name>.cpp. Linked whole-archive through handflow_builtin,
# so the static registrars (HF_REGISTER_NODE) are never dropped by the linker.
file(GLOB_RECURSE HANDFLOW_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(handflow_nodes STATIC ${HANDFLOW_NODE_SOURCES})
target_link_libraries(handflow_nodes PUBLIC handflow_core ${OpenCV_LIBS} Eigen3::Eigen yaml-cpp)

add_library(handflow_builtin INTERFACE)
target_link_libraries(handflow_builtin INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,handflow_nodes>" handflow_core)
