# render/: off-screen VTK pictures and videos from run snapshots. Never links into engine/.
set(ROCKLAB_HAVE_RENDER OFF PARENT_SCOPE)
find_package(VTK 9 QUIET)
if(NOT VTK_FOUND)
  message(WARNING "render/ disabled: needs VTK 9 (libvtk9-dev) and OSMesa (libosmesa6-dev)")
  return()
endif()
set(ROCKLAB_HAVE_RENDER ON PARENT_SCOPE)
# (library target rocklab_render is defined here)
