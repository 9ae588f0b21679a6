# app/gui: `rocklab-gui`, the Qt desktop view of a run directory (docs/GUI.md).
# Optional: without Qt5 or VTK's Qt module the rest of RockLab still builds.

find_package(Qt5 5.15 QUIET COMPONENTS Widgets)
# IOImage is needed on top of the listed modules for vtkPNGWriter (--screenshot).
find_package(VTK 9 QUIET COMPONENTS
  GUISupportQt RenderingOpenGL2 RenderingCore IOXML IOImage FiltersSources InteractionStyle
  RenderingAnnotation)

if(NOT Qt5_FOUND OR NOT VTK_FOUND)
  message(WARNING "GUI disabled: needs Qt5 (qtbase5-dev) and VTK's Qt module (libvtk9-qt-dev)")
  set(ROCKLAB_HAVE_GUI OFF PARENT_SCOPE)
  return()
endif()

add_executable(rocklab-gui
  main.cpp
  main_window.cpp
  main_window.hpp
  particle_view.cpp
  particle_view.hpp
  run_directory.cpp
  run_directory.hpp
  fields.cpp
  fields.hpp
)
# Only main_window.hpp declares Q_OBJECT; AUTOMOC finds it among the listed headers.
set_target_properties(rocklab-gui PROPERTIES AUTOMOC ON)
target_compile_features(rocklab-gui PRIVATE cxx_std_20)
target_compile_options(rocklab-gui PRIVATE -Wall -Wextra)
if(PROJECT_VERSION)
  target_compile_definitions(rocklab-gui PRIVATE ROCKLAB_VERSION="${PROJECT_VERSION}")
endif()
target_link_libraries(rocklab-gui PRIVATE Qt5::Widgets ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
# Registers the OpenGL2/interaction factory overrides; without it VTK renders nothing.
vtk_module_autoinit(TARGETS rocklab-gui MODULES ${VTK_LIBRARIES})

set(ROCKLAB_HAVE_GUI ON PARENT_SCOPE)
