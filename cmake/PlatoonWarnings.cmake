# Warnings and floating-point rules shared by every target of the project.
add_library(platoon_warnings INTERFACE)
target_compile_options(platoon_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# Results must be bit-identical across ISAs (SSE2, AVX2, AVX-512) and between the scalar reference
# and the vectorised kernel: no contraction of a*b+c into an FMA, no value-changing optimisations.
add_library(platoon_fp INTERFACE)
target_compile_options(platoon_fp INTERFACE -ffp-contract=off -fno-fast-math -fno-trapping-math)

if(PLATOON_SANITIZE)
  add_compile_options(-fsanitize=${PLATOON_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PLATOON_SANITIZE})
endif()
