add_library(tide_grids
  active_region.cpp
  mac_grid.cpp
  quadtree_grid.cpp
  grid_factory.cpp
  solid_geometry.cpp
)
target_link_libraries(tide_grids PUBLIC tide_core)
