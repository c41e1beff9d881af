# CMake toolchain file: a Cortex-M4F (ARMv7E-M, single-precision FPU, hard
# float ABI) with Debian's arm-none-eabi-gcc (package gcc-arm-none-eabi).
#
#     cmake -S croc-ffi/cmake -B build -DCMAKE_TOOLCHAIN_FILE=croc-ffi/cmake/toolchain-arm-none-eabi.cmake
#
# The matching Rust target is thumbv7em-none-eabihf (CROC_RUST_TARGET in
# CMakeLists.txt, its default when cross-compiling for arm).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CROC_ARM_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the cross tools (gcc, objcopy, size)")
set(CMAKE_C_COMPILER "${CROC_ARM_PREFIX}gcc")
set(CMAKE_ASM_COMPILER "${CROC_ARM_PREFIX}gcc")

# No operating system to link a test program for: compiler checks build a
# static library instead of an executable.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# The CPU, for every language and the link (the float ABI must match the
# Rust library's: thumbv7em-none-eabihf passes floats in s0-s15).
set(CROC_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${CROC_ARM_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${CROC_ARM_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${CROC_ARM_CPU_FLAGS}")

# Headers and libraries of the target only; programs of the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
