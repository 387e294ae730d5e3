# Tests: cmocka unit tests per component, physics invariants, paper figures, bad input.
find_library(CMOCKA_LIB cmocka REQUIRED)
set(DDH_MODELS ${PROJECT_SOURCE_DIR}/models)

function(ddh_test name)
  add_executable(${name} ${name}.c testutil.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${UDUNITS_INCLUDE} ${SUNDIALS_INCLUDE})
  target_link_libraries(${name} PRIVATE ddh_static ${CMOCKA_LIB})
  target_compile_definitions(${name} PRIVATE DDH_MODELS="${DDH_MODELS}"
    DDH_EXE="$<TARGET_FILE:ddh>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "CMOCKA_MESSAGE_OUTPUT=stdout;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
endfunction()

foreach(t test_units test_components test_physics test_paper test_badinput test_cli test_alloc
    test_leakage test_energy test_sweep test_fit test_size test_plot test_ctrl test_control test_fmu)
  ddh_test(${t})
endforeach()
# the MPI sweep test runs only where ddh was built with MPI
if(DDH_MPIEXEC)
  target_compile_definitions(test_sweep PRIVATE DDH_MPIEXEC="${DDH_MPIEXEC}")
endif()
# count libddh's allocations while a run advances
target_link_options(test_alloc PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
# the FMU harness: unzips with libzip, parses modelDescription.xml with expat, dlopens
find_library(EXPAT_LIB expat REQUIRED)
target_link_libraries(test_fmu PRIVATE ${EXPAT_LIB} ${CMAKE_DL_LIBS})
add_dependencies(test_fmu ddh_fmu)
if(DDH_SANITIZE)
  target_compile_definitions(test_fmu PRIVATE DDH_SANITIZED=1)
endif()
