# libcroc.a in a CMake project, as a C firmware builds it: cargo builds the
# library (croc-ffi/staticlib) into this build tree, an IMPORTED target
# `croc::croc` carries it with its headers, and programs link that target.
#
#   host:      cmake -S croc-ffi/cmake -B build && cmake --build build && ctest --test-dir build
#              (croc-ffi/c/example.c, run by CTest)
#   Cortex-M4F cmake -S croc-ffi/cmake -B build-m4 \
#                  -DCMAKE_TOOLCHAIN_FILE=croc-ffi/cmake/toolchain-arm-none-eabi.cmake ...
#              (firmware/: an image for QEMU's mps2-an386)
#
# croc-ffi/cmake/run.sh does both, with the cargo settings the thumb build
# needs. README.md lists the cache variables.
cmake_minimum_required(VERSION 3.25)
project(croc_cmake LANGUAGES C)

get_filename_component(CROC_FFI_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
get_filename_component(CROC_REPO_DIR "${CROC_FFI_DIR}/.." ABSOLUTE)

# ---- what this build holds --------------------------------------------
# A cross build (a toolchain file) is the firmware's; a native one the
# host example's. Either can be chosen explicitly.
if(CMAKE_CROSSCOMPILING)
  set(_croc_firmware ON)
else()
  set(_croc_firmware OFF)
endif()
option(CROC_BUILD_FIRMWARE "Build the Cortex-M4F image firmware/ (a cross build)" ${_croc_firmware})
if(CROC_BUILD_FIRMWARE)
  set(_croc_example OFF)
else()
  set(_croc_example ON)
endif()
option(CROC_BUILD_EXAMPLE "Build croc-ffi/c/example.c and test it with CTest (a host build)" ${_croc_example})

# ---- how cargo is run ----------------------------------------------------
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(_croc_triple thumbv7em-none-eabihf)
else()
  set(_croc_triple "")
endif()
set(CROC_RUST_TARGET "${_croc_triple}" CACHE STRING
    "Rust target triple passed to cargo --target (empty: the host, no --target)")
find_program(CROC_CARGO NAMES cargo DOC "The cargo that builds libcroc.a")
if(NOT CROC_CARGO)
  message(FATAL_ERROR "cargo not found: set CROC_CARGO")
endif()
set(CROC_CARGO_ENV "" CACHE STRING
    "Environment for cargo, a list of VAR=VALUE (e.g. RUSTC=/usr/bin/rustc;RUSTC_BOOTSTRAP=1;CARGO_HOME=...)")
set(CROC_CARGO_FLAGS "" CACHE STRING
    "More arguments of `cargo build`, a list (e.g. -Z;build-std=core)")
set(CROC_CARGO_TARGET_DIR "${CMAKE_CURRENT_BINARY_DIR}/cargo" CACHE PATH "cargo's --target-dir")

# ---- what libcroc.a holds (croc-ffi/staticlib's features, build.rs's env) --
if(CROC_BUILD_FIRMWARE)
  # f32 only, cones computed from contacts; the firmware's two variants;
  # capacities that fit its walking step (412 rows, 3 phases, cones of at
  # most 38 rows).
  set(_croc_no_default ON)
  set(_croc_features "f32,contacts")
  set(_croc_variants "c0_dc0_dc1_c1,c0_dc0_dc1_ddc1")
  set(_croc_caps 512 3 64 96)
else()
  # The library as shipped: croc-ffi/c/example.c uses f64, angular momentum,
  # three variants and the default capacities (empty: build.rs's own).
  set(_croc_no_default OFF)
  set(_croc_features "")
  set(_croc_variants "")
  set(_croc_caps "" "" "" "")
endif()
option(CROC_NO_DEFAULT_FEATURES "cargo --no-default-features" ${_croc_no_default})
set(CROC_FEATURES "${_croc_features}" CACHE STRING
    "cargo --features of croc-ffi/staticlib (f32, f64, contacts, angular), comma-separated")
set(CROC_VARIANTS "${_croc_variants}" CACHE STRING
    "Curve variants the library holds, comma-separated canonical names (empty: all)")
set(_croc_cap_names ROWS PHASES CONE_ROWS RAYS)
set(_croc_cap_docs
    "Rows of a solver's workspace"
    "Phases of a problem"
    "Rows of one phase's contact wrench cone"
    "Rays of a cone computation")
foreach(i RANGE 3)
  list(GET _croc_cap_names ${i} cap)
  list(GET _croc_caps ${i} default)
  list(GET _croc_cap_docs ${i} doc)
  set(CROC_MAX_${cap} "${default}" CACHE STRING "${doc} (env CROC_MAX_${cap} of cargo; empty: the library's default)")
  if(NOT CROC_MAX_${cap} STREQUAL "" AND NOT CROC_MAX_${cap} MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "CROC_MAX_${cap} must be a positive integer or empty, not `${CROC_MAX_${cap}}`")
  endif()
endforeach()

# ---- the cargo build -----------------------------------------------------
if(CROC_RUST_TARGET)
  set(CROC_LIB_DIR "${CROC_CARGO_TARGET_DIR}/${CROC_RUST_TARGET}/release")
else()
  set(CROC_LIB_DIR "${CROC_CARGO_TARGET_DIR}/release")
endif()
set(CROC_LIBRARY "${CROC_LIB_DIR}/libcroc.a")
# Written by croc-ffi/build.rs next to the library: the solver's bytes and
# alignment, and the capacities, of this build.
set(CROC_CONFIG_HEADER "${CROC_LIB_DIR}/croc_config.h")

# The variants and the capacities always set (or unset), so that the
# calling shell's do not leak in; croc_config.h written where this project
# looks for it. (MAKEFLAGS unset: make does not hand its jobserver to this
# command, and cargo warns about the one it names.)
set(_croc_env ${CROC_CARGO_ENV} "CROC_VARIANTS=${CROC_VARIANTS}" "CROC_CONFIG_DIR=${CROC_LIB_DIR}")
set(_croc_unset --unset=MAKEFLAGS --unset=MFLAGS)
foreach(cap IN LISTS _croc_cap_names)
  if(CROC_MAX_${cap} STREQUAL "")
    list(APPEND _croc_unset "--unset=CROC_MAX_${cap}")
  else()
    list(APPEND _croc_env "CROC_MAX_${cap}=${CROC_MAX_${cap}}")
  endif()
endforeach()
set(_croc_cargo_args build --release
    --manifest-path "${CROC_FFI_DIR}/staticlib/Cargo.toml"
    --target-dir "${CROC_CARGO_TARGET_DIR}")
if(CROC_RUST_TARGET)
  list(APPEND _croc_cargo_args --target "${CROC_RUST_TARGET}")
endif()
if(CROC_NO_DEFAULT_FEATURES)
  list(APPEND _croc_cargo_args --no-default-features)
endif()
if(NOT CROC_FEATURES STREQUAL "")
  list(APPEND _croc_cargo_args --features "${CROC_FEATURES}")
endif()
list(APPEND _croc_cargo_args ${CROC_CARGO_FLAGS})

if(CROC_RUST_TARGET)
  set(_croc_for "${CROC_RUST_TARGET}")
else()
  set(_croc_for "the host")
endif()
# Always run: cargo knows whether anything changed (sources, features, env).
add_custom_target(croc_cargo
  COMMAND "${CMAKE_COMMAND}" -E env ${_croc_unset} ${_croc_env} "${CROC_CARGO}" ${_croc_cargo_args}
  BYPRODUCTS "${CROC_LIBRARY}" "${CROC_CONFIG_HEADER}"
  WORKING_DIRECTORY "${CROC_REPO_DIR}"
  COMMENT "cargo: libcroc.a for ${_croc_for}"
  USES_TERMINAL
  VERBATIM)

# An imported target must name include directories that exist.
file(MAKE_DIRECTORY "${CROC_LIB_DIR}")
add_library(croc::croc STATIC IMPORTED GLOBAL)
set_target_properties(croc::croc PROPERTIES
  IMPORTED_LOCATION "${CROC_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${CROC_FFI_DIR}/include;${CROC_LIB_DIR}")
add_dependencies(croc::croc croc_cargo)

# C code here: C11, no warning.
set(CROC_C_WARNINGS -Wall -Wextra -Werror)

# ---- host: croc-ffi/c/example.c ------------------------------------------
if(CROC_BUILD_EXAMPLE)
  add_executable(croc_example "${CROC_FFI_DIR}/c/example.c")
  set_target_properties(croc_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(croc_example PRIVATE ${CROC_C_WARNINGS})
  target_link_libraries(croc_example PRIVATE croc::croc m)
  enable_testing()
  add_test(NAME c_example COMMAND croc_example)
endif()

# ---- Cortex-M4F: firmware/ -----------------------------------------------
if(CROC_BUILD_FIRMWARE)
  set(_fw "${CMAKE_CURRENT_LIST_DIR}/firmware")
  set(CROC_LINKER_SCRIPT "${_fw}/mps2-an386.ld" CACHE FILEPATH "The firmware's linker script")
  add_executable(croc_firmware "${_fw}/main.c" "${_fw}/startup.c" "${_fw}/semihosting.c")
  set_target_properties(croc_firmware PROPERTIES
    SUFFIX .elf
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINK_DEPENDS "${CROC_LINKER_SCRIPT}")
  # Freestanding: no C library, our own start-up; f32 all the way
  # (-Wdouble-promotion: a double would be soft-float on this FPU).
  target_compile_options(croc_firmware PRIVATE ${CROC_C_WARNINGS} -Wdouble-promotion
    -ffreestanding -ffunction-sections -fdata-sections)
  # (-z noexecstack: no object of a bare-metal build has a .note.GNU-stack
  # section, and GNU ld 2.39+ warns about each that lacks one.)
  target_link_options(croc_firmware PRIVATE -nostdlib "-T${CROC_LINKER_SCRIPT}"
    -Wl,--gc-sections -Wl,-z,noexecstack "-Wl,-Map=$<TARGET_FILE:croc_firmware>.map")
  # libgcc after libcroc.a: the helpers either may call.
  target_link_libraries(croc_firmware PRIVATE croc::croc gcc)
  # The CPU's flags once more (the toolchain file's, which a
  # -DCMAKE_C_FLAGS=... would replace): the float ABI must be the library's.
  if(DEFINED CROC_ARM_CPU_FLAGS)
    separate_arguments(_croc_cpu UNIX_COMMAND "${CROC_ARM_CPU_FLAGS}")
    target_compile_options(croc_firmware PRIVATE ${_croc_cpu})
    target_link_options(croc_firmware PRIVATE ${_croc_cpu})
  endif()

  find_program(CROC_SIZE NAMES "${CROC_ARM_PREFIX}size" arm-none-eabi-size size)
  if(CROC_SIZE)
    add_custom_command(TARGET croc_firmware POST_BUILD
      COMMAND "${CROC_SIZE}" "$<TARGET_FILE:croc_firmware>"
      VERBATIM)
  endif()

  # `ctest` runs the image in QEMU: its exit status is the firmware's.
  find_program(CROC_QEMU NAMES qemu-system-arm)
  if(CROC_QEMU)
    enable_testing()
    add_test(NAME firmware_in_qemu
      COMMAND "${CROC_QEMU}" -M mps2-an386 -cpu cortex-m4 -nographic
              -semihosting-config enable=on,target=native -kernel "$<TARGET_FILE:croc_firmware>")
    set_tests_properties(firmware_in_qemu PROPERTIES TIMEOUT 120)
  endif()
endif()
