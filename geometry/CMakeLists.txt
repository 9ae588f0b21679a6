# geometry/: scanned mesh -> cleaned closed surface -> spherical harmonics -> sphere-filled block.
# Optional: switches itself off with a clear message when a package is missing.
set(ROCKLAB_HAVE_GEOMETRY OFF PARENT_SCOPE)
find_package(Eigen3 3.4 QUIET NO_MODULE)
find_package(assimp QUIET)
find_package(CGAL QUIET)
if(NOT Eigen3_FOUND OR NOT assimp_FOUND OR NOT CGAL_FOUND)
  message(WARNING "geometry/ disabled: needs Eigen3 (libeigen3-dev), assimp (libassimp-dev) and CGAL (libcgal-dev); "
                  "found Eigen3=${Eigen3_FOUND} assimp=${assimp_FOUND} CGAL=${CGAL_FOUND}")
  return()
endif()
set(ROCKLAB_HAVE_GEOMETRY ON PARENT_SCOPE)
# (library target rocklab_geometry is defined here)
