# Compiler warnings and sanitizers, applied through the zenith_warnings interface target
# so that third-party code (generated or packaged) keeps its own flags.
add_library(zenith_warnings INTERFACE)
target_compile_options(zenith_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(ZENITH_WERROR)
  target_compile_options(zenith_warnings INTERFACE -Werror)
endif()

if(ZENITH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
