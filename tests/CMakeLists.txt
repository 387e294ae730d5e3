# Tests: cmocka unit tests per component, physics invariants, paper figures, bad input.
find_library(CMOCKA_LIB cmocka REQUIRED)
set(DDH_MODELS ${PROJECT_SOURCE_DIR}/models)

function(ddh_test name)
  add_executable(${name} ${name}.c testutil.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${UDUNITS_INCLUDE} ${SUNDIALS_INCLUDE})
  target_link_libraries(${name} PRIVATE ddh_static ${CMOCKA_LIB})
  target_compile_definitions(${name} PRIVATE DDH_MODELS="${DDH_MODELS}"
    DDH_EXE="$<TARGET_FILE:ddh>")
  if(NOT "${ARGV1}" STREQUAL "NOTEST")
    ddh_add_test(${name} ${name})
  endif()
endfunction()

# one CTest entry running executable exe with extra arguments
function(ddh_add_test name exe)
  add_test(NAME ${name} COMMAND ${exe} ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "CMOCKA_MESSAGE_OUTPUT=stdout;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
endfunction()

foreach(t test_units test_components test_physics test_paper test_badinput test_cli test_alloc
    test_leakage test_energy test_sweep test_fit test_size test_plot test_ctrl test_fmu
    test_solver test_compose test_outputs)
  ddh_test(${t})
endforeach()
# the compiler against a sum it got wrong at -O3 (CMakeLists.txt: -fno-tree-loop-vectorize):
# built at -O3 whatever the build type, with the project's other flags
add_executable(test_vectorize test_vectorize.c)
target_compile_options(test_vectorize PRIVATE -O3)
ddh_add_test(test_vectorize test_vectorize)
# test_control's long duty-cycle tests (and the excavator's cycles) run as their own CTest
# entries, in parallel with the rest (run the executable without arguments for all of it)
ddh_test(test_control NOTEST)
ddh_add_test(test_control test_control --skip sensorless_ten_cycles --skip case1_drain_limit
             --skip excavator_cycles)
ddh_add_test(test_control_sensorless test_control --only sensorless_ten_cycles)
ddh_add_test(test_control_case1 test_control --only case1_drain_limit)
ddh_add_test(test_control_excavator test_control --only excavator_cycles)
# the MPI sweep test runs only where ddh was built with MPI
if(DDH_MPIEXEC)
  target_compile_definitions(test_sweep PRIVATE DDH_MPIEXEC="${DDH_MPIEXEC}")
endif()
# the project's .clang-format is one that Debian 12's clang-format reads (when installed)
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format_config COMMAND ${CLANG_FORMAT} --dry-run
    ${PROJECT_SOURCE_DIR}/src/sim/rhs.c WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(clang_format_config PROPERTIES FAIL_REGULAR_EXPRESSION "error:")
endif()
# the shared library exports only what include/ddh/ declares
add_test(NAME exported_symbols COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-exports
  $<TARGET_FILE:ddh_shared> ${PROJECT_SOURCE_DIR})
# golden runs: every shipped model against tests/golden/ (test_golden --update rewrites them)
ddh_test(test_golden)
target_compile_definitions(test_golden PRIVATE DDH_GOLDEN="${PROJECT_SOURCE_DIR}/tests/golden")
# count libddh's allocations while a run advances
target_link_options(test_alloc PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
# the FMU harness: unzips with libzip, parses modelDescription.xml with expat, dlopens
find_library(EXPAT_LIB expat REQUIRED)
target_link_libraries(test_fmu PRIVATE ${EXPAT_LIB} ${CMAKE_DL_LIBS})
add_dependencies(test_fmu ddh_fmu)
if(DDH_SANITIZE)
  target_compile_definitions(test_fmu PRIVATE DDH_SANITIZED=1)
endif()
# the Python package (python/tests, pytest) against this build's libddh and ddh, with
# Debian's python3 (where Debian's cffi, NumPy, SciPy and pandas are); its C declarations
# must be those of include/ddh/ (scripts/gen-cdef)
find_program(DDH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME python COMMAND ${DDH_PYTHON} -m pytest -q -p no:cacheprovider
  ${PROJECT_SOURCE_DIR}/python/tests)
set(DDH_PYTHON_ENV "DDH_LIBRARY=$<TARGET_FILE:ddh_shared>" "DDH_EXE=$<TARGET_FILE:ddh>"
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/python" "PYTHONDONTWRITEBYTECODE=1")
if(DDH_SANITIZE)
  # an instrumented libddh in an uninstrumented interpreter: the runtimes come first; the
  # interpreter's own allocations at exit are not libddh's leaks
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE DDH_ASAN_RT OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so
    OUTPUT_VARIABLE DDH_UBSAN_RT OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND DDH_PYTHON_ENV "LD_PRELOAD=${DDH_ASAN_RT}:${DDH_UBSAN_RT}"
    "ASAN_OPTIONS=detect_leaks=0" "PYTHONMALLOC=malloc")
endif()
set_tests_properties(python PROPERTIES ENVIRONMENT "${DDH_PYTHON_ENV}")
add_test(NAME python_cdef COMMAND ${PROJECT_SOURCE_DIR}/scripts/gen-cdef --check)
