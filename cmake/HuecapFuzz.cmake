# HUECAP_BUILD_FUZZ: every library is compiled with libFuzzer's coverage instrumentation plus
# AddressSanitizer and UndefinedBehaviorSanitizer, so the targets in tests/fuzz/ see the
# readers' branches and any bad memory access or undefined behaviour in them. Clang only.
if(NOT HUECAP_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HUECAP_BUILD_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (compiler now: ${CMAKE_CXX_COMPILER_ID})")
endif()
if(HUECAP_SANITIZE)
  message(FATAL_ERROR "HUECAP_BUILD_FUZZ already builds with ASan and UBSan; leave HUECAP_SANITIZE off")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)
