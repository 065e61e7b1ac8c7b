# Every plugins/<name>/ with a CMakeLists.txt is a plugin (a shared library in build/plugins/).

# handflow_add_plugin(NAME sources...): a loadable plugin linked against the engine only, built
# into build/plugins/ and installed into <prefix>/lib/handflow/plugins/. The same function comes
# with find_package(handflow) for plugins built outside this tree (cmake/handflowConfig.cmake.in).
function(handflow_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE handflow::core)
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${HANDFLOW_PLUGIN_DIR}
                                           INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS ${name} LIBRARY DESTINATION lib/handflow/plugins)
endfunction()

file(GLOB HANDFLOW_PLUGIN_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${HANDFLOW_PLUGIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

