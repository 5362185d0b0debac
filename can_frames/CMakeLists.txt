# The CAN layer: frame table and codecs, bus API with its SocketCAN and built-in backends,
# candump-format logs, and the command-line tools. One folder per component.
foreach(component frames log socketcan sim bus tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
