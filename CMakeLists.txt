# ddh - direct-driven hydraulics toolkit. The library (static and shared), the ddh command,
# the tests (CTest + cmocka) and the benchmark. Dependencies are Debian 12 packages; see
# scripts/install-deps.
cmake_minimum_required(VERSION 3.20)
project(ddh VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DDH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DDH_WERROR "Treat warnings as errors" ON)
option(DDH_TESTS "Build the tests" ON)
option(DDH_MPI "Build ddh sweep with MPI, if an MPI is installed" ON)
option(DDH_FUZZ "Build the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
# GCC 12.2 (Debian 12's) at -O3 vectorizes a total over an array of structs, of a member and
# of each entry of an array member, wrongly (tests/test_vectorize.c: 743 for 428), and the
# machine audits sum so: its loop vectorizer stays off (prototype2: 3.53 against 3.64 ms per
# run with it, the same within the host's noise)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-tree-loop-vectorize)
endif()
if(DDH_WERROR)
  add_compile_options(-Werror)
endif()
if(DDH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DDH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
find_path(UDUNITS_INCLUDE udunits2.h PATH_SUFFIXES udunits2 REQUIRED)
find_library(UDUNITS_LIB udunits2 REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(ZIP REQUIRED IMPORTED_TARGET libzip)
# libmatio: its header at build time; the library is opened when a MAT-file is written
# (src/io/mat.c says why)
find_path(MATIO_INCLUDE matio.h REQUIRED)
find_path(CSV_INCLUDE csv.h REQUIRED)
find_library(CSV_LIB csv REQUIRED)
find_path(SUNDIALS_INCLUDE cvode/cvode.h REQUIRED)
foreach(lib sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
  find_library(${lib}_LIB ${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBS ${${lib}_LIB})
endforeach()
# SuiteSparse KLU: the sparse LU of large blocks of the Newton matrix (src/sim/sparse_lu.c)
find_path(KLU_INCLUDE klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIB klu REQUIRED)

# the simulator core: what the FMU binary carries too
set(DDH_CORE_SOURCES
  src/util/error.c src/util/num.c
  src/model/spec_core.c src/model/compile.c src/model/sections.c
  src/model/export.c src/model/vars.c src/model/sparsity.c src/model/zones.c
  src/components/fluid.c src/components/node.c src/components/pmsm.c src/components/pump.c
  src/components/gearbox.c src/components/cylinder.c src/components/accumulator.c
  src/components/mass.c src/components/boom.c src/components/check_valve.c
  src/components/relief_valve.c src/components/orifice.c src/components/hose.c
  src/components/tank.c src/components/holding_valve.c src/components/dc_source.c
  src/components/ambient.c src/components/thermal_conductance.c src/components/cooler.c
  src/components/battery.c
  src/components/supercapacitor.c src/components/dc_dc.c src/components/brake_chopper.c
  src/components/dc_load.c src/components/engine.c src/components/generator.c
  src/components/ems.c src/components/excavator.c src/components/ls_pump.c
  src/components/ls_valve.c src/components/operator.c
  src/components/swing.c
  src/components/drive.c src/components/types.c
  src/sim/rhs.c src/sim/solver.c src/sim/control.c src/sim/sdirk.c
  src/sim/newton.c src/sim/esdirk.c src/sim/cvode.c)
set(DDH_SOURCES ${DDH_CORE_SOURCES}
  src/model/spec.c src/model/compose.c src/model/units.c src/sim/sparse_lu.c
  src/io/csv.c src/io/json.c src/util/outfile.c src/util/dtoa.c src/io/mat.c src/io/samples.c
  src/analysis/leakage.c src/analysis/energy.c src/analysis/machine.c src/analysis/thermal.c src/analysis/sweep.c src/analysis/fit.c
  src/analysis/size.c src/analysis/size_machine.c src/analysis/compare.c src/plot/ticks.c src/plot/figure.c
  src/io/measured.c src/io/fmu_export.c)

# The drive's control program: freestanding C99, the same sources as `make ctrl-arm`
# builds for the Cortex-M4F, linked into the library for software in the loop.
set(DDHC_SOURCES ctrl/src/pi.c ctrl/src/profile.c ctrl/src/encoder.c ctrl/src/estimator.c
  ctrl/src/fault.c ctrl/src/drive.c)
add_library(ddhc OBJECT ${DDHC_SOURCES})
set_target_properties(ddhc PROPERTIES C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_compile_options(ddhc PRIVATE -ffreestanding -Wdouble-promotion)
target_include_directories(ddhc PUBLIC ctrl/include)

add_library(ddh_obj OBJECT ${DDH_SOURCES})
# libddh exports what include/ddh/ declares and nothing else (the headers mark it default;
# tests/check-exports checks the shared library)
set_target_properties(ddh_obj PROPERTIES C_VISIBILITY_PRESET hidden)
target_include_directories(ddh_obj PUBLIC include ctrl/include PRIVATE src ${UDUNITS_INCLUDE} ${SUNDIALS_INCLUDE} ${KLU_INCLUDE} ${MATIO_INCLUDE})
target_link_libraries(ddh_obj PUBLIC PkgConfig::FYAML PkgConfig::GSL PkgConfig::CAIRO PkgConfig::ZIP)
# ddh fmu packages the FMU binary built here
set_source_files_properties(src/io/fmu_export.c PROPERTIES
  COMPILE_DEFINITIONS DDH_FMU_BINARY="$<TARGET_FILE:ddh_fmu>")

set(DDH_LINK PkgConfig::FYAML PkgConfig::GSL PkgConfig::CAIRO PkgConfig::ZIP ${CMAKE_DL_LIBS} ${UDUNITS_LIB} ${SUNDIALS_LIBS} ${KLU_LIB} ${CSV_LIB} Threads::Threads m)
add_library(ddh_static STATIC $<TARGET_OBJECTS:ddh_obj> $<TARGET_OBJECTS:ddhc>)
set_target_properties(ddh_static PROPERTIES OUTPUT_NAME ddh)
target_include_directories(ddh_static PUBLIC include ctrl/include)
target_link_libraries(ddh_static PUBLIC ${DDH_LINK})
add_library(ddh_shared SHARED $<TARGET_OBJECTS:ddh_obj> $<TARGET_OBJECTS:ddhc>)
set_target_properties(ddh_shared PROPERTIES OUTPUT_NAME ddh VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(ddh_shared PUBLIC include)
target_link_libraries(ddh_shared PRIVATE ${DDH_LINK})

# The FMU binary (docs/fmu.md): the core, SI-only units, the FMI 3.0 and 2.0 entry points.
# libfyaml and SUNDIALS are linked statically (Debian's archives are position-independent)
# and hidden, so that the FMU needs nothing beyond libc and libm on the importer's machine.
foreach(lib fyaml sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
  find_library(${lib}_STATIC lib${lib}.a REQUIRED)
  list(APPEND FMU_STATIC_LIBS ${${lib}_STATIC})
endforeach()
add_library(ddh_fmu SHARED ${DDH_CORE_SOURCES} src/model/units_si.c fmu/instance.c fmu/fmi3.c
  fmu/fmi2.c $<TARGET_OBJECTS:ddhc>)
set_target_properties(ddh_fmu PROPERTIES OUTPUT_NAME ddh-fmu C_VISIBILITY_PRESET hidden)
# the FMU's Newton matrices are dense inverses per block: it carries no KLU
target_compile_definitions(ddh_fmu PRIVATE DDH_NO_KLU=1)
target_include_directories(ddh_fmu PRIVATE include ctrl/include src fmu ${SUNDIALS_INCLUDE})
target_include_directories(ddh_fmu PRIVATE $<TARGET_PROPERTY:PkgConfig::FYAML,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(ddh_fmu PRIVATE ${FMU_STATIC_LIBS} m)
target_link_options(ddh_fmu PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,defs
  -Wl,--version-script=${PROJECT_SOURCE_DIR}/fmu/exports.map)
set_target_properties(ddh_fmu PROPERTIES LINK_DEPENDS ${PROJECT_SOURCE_DIR}/fmu/exports.map)

add_executable(ddh cli/main.c cli/common.c cli/simulate.c cli/check.c cli/params.c cli/leakage.c
  cli/energy.c cli/thermal.c cli/sweep.c cli/fit.c cli/size.c cli/plot.c cli/figures.c cli/report.c
  cli/fmu.c cli/compare.c)
add_dependencies(ddh ddh_fmu)
target_link_libraries(ddh PRIVATE ddh_static Threads::Threads)
target_compile_definitions(ddh PRIVATE DDH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(DDH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    target_link_libraries(ddh PRIVATE MPI::MPI_C)
    target_compile_definitions(ddh PRIVATE DDH_MPI=1)
    set(DDH_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpirun for the tests")
  endif()
endif()

add_executable(ddh-bench bench/bench_sim.c)
target_link_libraries(ddh-bench PRIVATE ddh_static)
add_executable(ddh-bench-ctrl bench/bench_ctrl.c $<TARGET_OBJECTS:ddhc>)
target_include_directories(ddh-bench-ctrl PRIVATE ctrl/include)
target_link_libraries(ddh-bench-ctrl PRIVATE m)

if(DDH_FUZZ)
  # one target per input format: the YAML model, the flat (FMU) model, a measured CSV, the
  # pump catalog, a simulation state; and one for the numbers the CSV writer makes
  add_executable(fuzz_model tests/fuzz/fuzz_model.c)
  add_executable(fuzz_flat tests/fuzz/fuzz_model.c)
  target_compile_definitions(fuzz_flat PRIVATE FUZZ_FLAT=1)
  add_executable(fuzz_csv tests/fuzz/fuzz_file.c)
  target_compile_definitions(fuzz_csv PRIVATE FUZZ_CSV=1)
  add_executable(fuzz_catalog tests/fuzz/fuzz_file.c)
  # a simulation state from outside (an FMU state), changed byte by byte
  add_executable(fuzz_state tests/fuzz/fuzz_state.c)
  target_include_directories(fuzz_state PRIVATE src)
  target_compile_definitions(fuzz_state PRIVATE
    DDH_FUZZ_STATE_MODEL="${PROJECT_SOURCE_DIR}/models/prototype2-position.yaml")
  # the CSV's numbers: read back bit for bit, no longer than the shortest
  add_executable(fuzz_dtoa tests/fuzz/fuzz_dtoa.c)
  target_include_directories(fuzz_dtoa PRIVATE src)
  foreach(t fuzz_model fuzz_flat fuzz_csv fuzz_catalog fuzz_state fuzz_dtoa)
    target_link_libraries(${t} PRIVATE ddh_static)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(DDH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
