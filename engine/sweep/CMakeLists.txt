# The sweep machinery, one subfolder per concept (docs/ARCHITECTURE.md, "Layers"): spec/ (the sweep
# file), plan/ (jobs and their ids), cache/ (blocks on disk), run/ (the job life cycle and sample
# policies), mpi/ (ranks and their messages), output/ (tables, job files, contrasts, figures).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
target_sources(platoon_sweep PRIVATE ${sources})
