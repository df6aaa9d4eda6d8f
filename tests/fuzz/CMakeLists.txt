# Fuzz targets (README.md here): one LLVMFuzzerTestOneInput per file, built two ways.
#  - always: fuzz_replay_<target>, the target with replay.c's main() against the ordinary
#    libraries; the ctest test of the same name replays corpus/<target>/ (fast, label fuzz).
#  - with clang and -DHS_FUZZ=ON: fuzz_<target>, a libFuzzer binary whose code under test is
#    compiled into it with coverage, ASan and UBSan; the ctest test of the same name fuzzes
#    for a fixed number of runs from seed 1 (run_fuzz.sh: corpus and finds in the build tree).
set(HS_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# each target and the library under test: the replay links it, the fuzzer compiles its
# sources in (instrumented) and links what it links
set(hs_fuzz_scene_lib hookswim_scene)
set(hs_fuzz_checkpoint_lib hookswim_run)
set(hs_fuzz_csv_lib hookswim_run)
set(hs_fuzz_targets scene checkpoint csv)
if(HS_RENDER)
  set(hs_fuzz_png_lib hookswim_media)
  list(APPEND hs_fuzz_targets png)
endif()

# runs per target for the ctest fuzz_<target> tests (about 5 s each on one core), and the
# longest input (bytes: a checkpoint's extra record alone is about 10 kB)
set(hs_fuzz_scene_runs 40000)
set(hs_fuzz_checkpoint_runs 40000)
set(hs_fuzz_csv_runs 15000)
set(hs_fuzz_png_runs 40000)
set(hs_fuzz_scene_max_len 8192)
set(hs_fuzz_checkpoint_max_len 32768)
set(hs_fuzz_csv_max_len 8192)
set(hs_fuzz_png_max_len 16384)

if(HS_FUZZ AND NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HS_FUZZ needs clang with libFuzzer (CC=clang; Debian: clang libclang-rt-14-dev)")
endif()

foreach(t ${hs_fuzz_targets})
  add_executable(fuzz_replay_${t} replay.c fuzz_${t}.c)
  target_link_libraries(fuzz_replay_${t} PRIVATE ${hs_fuzz_${t}_lib})
  add_test(NAME fuzz_replay_${t} COMMAND fuzz_replay_${t} ${HS_FUZZ_CORPUS}/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS fuzz TIMEOUT 120)

  if(HS_FUZZ)
    set(flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    get_target_property(lib_sources ${hs_fuzz_${t}_lib} SOURCES)
    get_target_property(lib_links ${hs_fuzz_${t}_lib} LINK_LIBRARIES)
    get_target_property(lib_includes ${hs_fuzz_${t}_lib} INCLUDE_DIRECTORIES)
    set(sources)
    foreach(s ${lib_sources})
      if(NOT IS_ABSOLUTE ${s})
        set(s ${PROJECT_SOURCE_DIR}/${s})
      endif()
      list(APPEND sources ${s})
    endforeach()
    add_executable(fuzz_${t} fuzz_${t}.c ${sources})
    target_compile_options(fuzz_${t} PRIVATE ${flags})
    target_link_options(fuzz_${t} PRIVATE ${flags})
    target_link_libraries(fuzz_${t} PRIVATE ${lib_links})
    if(lib_includes)
      target_include_directories(fuzz_${t} PRIVATE ${lib_includes})
    endif()
    add_test(NAME fuzz_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${t}>
             ${HS_FUZZ_CORPUS}/${t} ${CMAKE_CURRENT_BINARY_DIR}/${t} ${hs_fuzz_${t}_runs} ${hs_fuzz_${t}_max_len})
    set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endforeach()
