cmake_minimum_required(VERSION 3.18)
project(hookswim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HS_WERROR "Treat warnings as errors" OFF)

set(HS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wwrite-strings
    -Wcast-qual -Wmissing-prototypes -Wformat=2 -Wundef -Wvla)
if(HS_WERROR)
  list(APPEND HS_WARNINGS -Werror)
endif()
add_compile_options(${HS_WARNINGS})
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
if(HS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing (tests/fuzz/README.md): with clang, libFuzzer binaries fuzz_<target> and ctest
# tests that run them briefly; the corpus replays (fuzz_replay_<target>) are always built.
option(HS_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; Debian: libclang-rt-14-dev)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# the matrix assembly's threads (include/hookswim/parallel.h)
find_package(Threads REQUIRED)

# Physics core: geometry, kernels, quadrature, BEM, swimmer.  No GL, no FFmpeg, no I/O.
add_library(hookswim_core STATIC
  src/core/error.c
  src/core/quadrature.c
  src/core/mesh.c
  src/core/layer.c
  src/core/bem.c
  src/core/parallel.c
  src/core/helix.c
  src/core/rod.c
  src/core/swimmer.c
  src/core/dynamics.c
  src/core/steady.c
  src/core/stepper.c
  src/core/outcome.c
  src/core/flow.c)
target_include_directories(hookswim_core PUBLIC include)
# the quadrature's kernel loops vectorise only when sqrt need not set errno (results
# are the same: sqrt is correctly rounded either way)
set_source_files_properties(src/core/layer.c src/core/flow.c PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(hookswim_core PUBLIC PkgConfig::LAPACKE PkgConfig::OPENBLAS Threads::Threads
                      ${CMAKE_DL_LIBS} m)

# Scene files: INI reading (whole lines only), keys, presets, validation, the resolved scene.
add_library(hookswim_scene STATIC src/scene/ini.c src/scene/scene.c)
target_link_libraries(hookswim_scene PUBLIC hookswim_core PkgConfig::INIH)

# Studies and sweeps: drive the core over many scenes (above scene files, below the CLI).
add_library(hookswim_study STATIC src/study/sweep.c src/study/study.c)
target_link_libraries(hookswim_study PUBLIC hookswim_run hookswim_scene hookswim_core PkgConfig::CJSON PkgConfig::INIH)

# A run and its directory (file I/O above the core): checkpoints, whole-or-nothing
# writes, CSV reading, the directory's lock, and the run driver (run_dir.h).
add_library(hookswim_run STATIC src/run/checkpoint.c src/run/fileio.c src/run/csv.c src/run/lock.c
            src/run/run_dir.c)
target_link_libraries(hookswim_run PUBLIC hookswim_scene hookswim_core PkgConfig::CJSON)

# VTK XML files for ParaView (.vtp, .vti, .pvd): no library beyond the whole-or-nothing
# writes, so that a build without the renderer exports too.
add_library(hookswim_vtk STATIC src/media/vtk.c)
target_link_libraries(hookswim_vtk PUBLIC hookswim_run hookswim_core m)
# A run's states as VTK surfaces and path (the pose from the core, the files from vtk.c).
add_library(hookswim_export STATIC src/movie/export.c)
target_link_libraries(hookswim_export PUBLIC hookswim_vtk hookswim_core)

add_executable(hookswim src/cli/main.c src/cli/cli.c src/cli/help.c src/cli/cmd_resistance.c
  src/cli/cmd_steady.c src/cli/cmd_run.c src/cli/cmd_study.c src/cli/cmd_export.c)
# Studies over MPI (mpirun -np N hookswim study DIR): optional, Open MPI from Debian.
option(HS_MPI "Share a study's points among MPI ranks (libopenmpi-dev)" ON)
if(HS_MPI)
  find_package(MPI COMPONENTS C QUIET)
  if(MPI_C_FOUND)
    target_link_libraries(hookswim PRIVATE MPI::MPI_C)
    target_compile_definitions(hookswim PRIVATE HS_HAVE_MPI)
  else()
    message(STATUS "MPI not found: studies run on one machine only (apt-get install libopenmpi-dev)")
  endif()
endif()
target_link_libraries(hookswim PRIVATE hookswim_export hookswim_study hookswim_scene hookswim_run hookswim_core PkgConfig::CJSON ${CMAKE_DL_LIBS})
target_compile_definitions(hookswim PRIVATE HS_VERSION="${PROJECT_VERSION}")

# Off-screen renderer and media (PNG, MP4): everything that knows GL, FFmpeg, libpng or
# FreeType lives here, above the core.  -DHS_RENDER=OFF builds the simulator alone.
option(HS_RENDER "Build the off-screen renderer and the media layer" ON)
if(HS_RENDER)
  pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
  pkg_check_modules(AV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)

  # PNG stills and MP4 movies; no GL.
  add_library(hookswim_media STATIC src/media/png.c src/media/video.c src/media/imgdiff.c)
  target_link_libraries(hookswim_media PUBLIC hookswim_core PkgConfig::PNG PkgConfig::AV)

  # GL context (OSMesa and/or EGL surfaceless: at least one), drawing, overlay text.
  pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(NOT OSMESA_FOUND AND NOT EGL_FOUND)
    message(FATAL_ERROR "the renderer needs OSMesa (libosmesa6-dev) or EGL (libegl-dev libegl-mesa0); "
                        "-DHS_RENDER=OFF builds without it")
  endif()
  # shaders/*.vert|frag -> one generated C file of arrays, rebuilt when a shader changes
  set(HS_SHADERS ${PROJECT_SOURCE_DIR}/shaders/scene.vert ${PROJECT_SOURCE_DIR}/shaders/scene.frag
                 ${PROJECT_SOURCE_DIR}/shaders/wall.vert ${PROJECT_SOURCE_DIR}/shaders/wall.frag
                 ${PROJECT_SOURCE_DIR}/shaders/flow.vert ${PROJECT_SOURCE_DIR}/shaders/flow.frag)
  string(REPLACE ";" "," HS_SHADER_LIST "${HS_SHADERS}") # a list would split into arguments
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/shaders.c
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/shaders.c "-DFILES=${HS_SHADER_LIST}"
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${HS_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding shaders" VERBATIM)
  add_library(hookswim_render STATIC src/render/gl_context.c src/render/render.c src/render/text.c
              ${CMAKE_BINARY_DIR}/generated/shaders.c)
  target_include_directories(hookswim_render PRIVATE src/render)
  target_link_libraries(hookswim_render PUBLIC hookswim_core PkgConfig::FREETYPE)
  if(OSMESA_FOUND)
    target_compile_definitions(hookswim_render PRIVATE HS_HAVE_OSMESA)
    target_link_libraries(hookswim_render PUBLIC PkgConfig::OSMESA)
  endif()
  if(EGL_FOUND)
    target_compile_definitions(hookswim_render PRIVATE HS_HAVE_EGL)
    target_link_libraries(hookswim_render PUBLIC PkgConfig::EGL)
  endif()

  # Movies and stills of a run: states in, frames out (pose, interpolation, drawing,
  # encoding).  Joins the core to the renderer and media; the core does not know it.
  add_library(hookswim_movie STATIC src/movie/movie.c src/movie/flow_plane.c)
  target_link_libraries(hookswim_movie PUBLIC hookswim_render hookswim_media hookswim_core)
  target_sources(hookswim PRIVATE src/cli/cmd_render.c src/cli/cmd_imgdiff.c src/cli/cmd_field.c)
  target_link_libraries(hookswim PRIVATE hookswim_movie)
  target_compile_definitions(hookswim PRIVATE HS_HAVE_RENDER)
endif()

# Plots (figures, `hookswim plot`): PLplot with its cairo driver, optional.
option(HS_PLOT "Build the plots (PLplot, libplplot-dev plplot-driver-cairo)" ON)
if(HS_PLOT)
  pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
  if(PLPLOT_FOUND)
    add_library(hookswim_plot STATIC src/plot/plot.c src/plot/plot_cells.c src/plot/plot_map.c)
    target_link_libraries(hookswim_plot PUBLIC hookswim_core PkgConfig::PLPLOT m)
    # the paper's figures: drive the core (sweeps, studies) and plot
    add_library(hookswim_figure STATIC src/figure/figure.c src/figure/fig_study.c src/figure/fig_steady.c
                src/figure/fig_runs.c src/figure/fig_wall.c src/figure/fig_outcome.c)
    target_include_directories(hookswim_figure PRIVATE src/figure)
    target_link_libraries(hookswim_figure PUBLIC hookswim_study hookswim_run hookswim_plot hookswim_scene hookswim_core)
    if(TARGET hookswim_movie) # the pictures (Figs. 1, 2, 4, 10) need the renderer
      target_sources(hookswim_figure PRIVATE src/figure/fig_pictures.c)
      target_link_libraries(hookswim_figure PUBLIC hookswim_movie)
      target_compile_definitions(hookswim_figure PRIVATE HS_FIGURE_PICTURES)
    endif()
    target_sources(hookswim PRIVATE src/cli/cmd_plot.c src/cli/cmd_figure.c)
    target_link_libraries(hookswim PRIVATE hookswim_figure hookswim_plot)
    target_compile_definitions(hookswim PRIVATE HS_HAVE_PLOT)
  else()
    message(STATUS "PLplot not found: no plots (apt-get install libplplot-dev plplot-driver-cairo)")
  endif()
endif()

add_executable(bench_bem tests/bench/bench_bem.c)
target_link_libraries(bench_bem PRIVATE hookswim_core ${CMAKE_DL_LIBS})
add_executable(bench_run tests/bench/bench_run.c)
target_link_libraries(bench_run PRIVATE hookswim_core ${CMAKE_DL_LIBS})
add_executable(bench_assembly tests/bench/bench_assembly.c)
target_link_libraries(bench_assembly PRIVATE hookswim_core ${CMAKE_DL_LIBS})
add_executable(bench_ranks tests/bench/bench_ranks.c)
target_link_libraries(bench_ranks PRIVATE hookswim_core ${CMAKE_DL_LIBS})
add_executable(bench_wall tests/bench/bench_wall.c)
target_link_libraries(bench_wall PRIVATE hookswim_core ${CMAKE_DL_LIBS})
add_executable(bench_study tests/bench/bench_study.c)
target_link_libraries(bench_study PRIVATE hookswim_core ${CMAKE_DL_LIBS})
target_compile_definitions(bench_study PRIVATE HS_HOOKSWIM_EXE="$<TARGET_FILE:hookswim>")
# where the near-wall pitch comes from (issue 19): a table, a CSV and, with PLplot, a plot
add_executable(bench_pitch_origin tests/bench/bench_pitch_origin.c)
target_link_libraries(bench_pitch_origin PRIVATE hookswim_core)
if(TARGET hookswim_plot)
  target_link_libraries(bench_pitch_origin PRIVATE hookswim_plot)
  target_compile_definitions(bench_pitch_origin PRIVATE HS_HAVE_PLOT)
endif()
add_dependencies(bench_study hookswim)
if(HS_RENDER)
  add_executable(bench_render tests/bench/bench_render.c)
  target_link_libraries(bench_render PRIVATE hookswim_render hookswim_media hookswim_core)
endif()

enable_testing()
add_subdirectory(tests)
