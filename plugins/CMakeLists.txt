# Every plugins/<name>/ with a CMakeLists.txt is a plugin (a shared library in build/plugins/).

# handflow_add_plugin(NAME sources...): a loadable plugin linked against the engine only.
function(handflow_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE handflow_core)
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${HANDFLOW_PLUGIN_DIR})
endfunction()

file(GLOB HANDFLOW_PLUGIN_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${HANDFLOW_PLUGIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

