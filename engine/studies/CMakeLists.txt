# The paper's own studies (Table I beside the paper's, the Fig. 4 stability sweep). They are built
# into platoon::sweep, because the aggregator writes Table I's comparison.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(platoon_sweep PRIVATE ${sources})
