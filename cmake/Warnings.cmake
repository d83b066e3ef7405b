# Warnings for our own code only (interface target linked by every wbmo target).
add_library(wbmo_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wbmo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                                 -Wnon-virtual-dtor -Wno-deprecated-copy)
else()  # clang (the fuzz preset) has no -Wshadow=local
  target_compile_options(wbmo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor
                                                 -Wno-deprecated-copy)
endif()
if(WBMO_WERROR)
  target_compile_options(wbmo_warnings INTERFACE -Werror)
endif()
if(WBMO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
