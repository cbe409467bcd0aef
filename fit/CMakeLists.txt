# oris_fit: speech muscle contractions from lip dimensions (Ceres; Ceres and Eigen stay private).
find_package(Ceres REQUIRED)

oris_add_module(fit
  SOURCES
    lip_model.cpp
    fit_pose.cpp
    fit_track.cpp
    viseme_targets.cpp
    viseme_pool.cpp
    activation_track_io.cpp
    calibrate.cpp
    landmark_model.cpp
    fit_shape.cpp
  PUBLIC oris::rig
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
# Third-party headers are SYSTEM so their warnings are not ours (Ceres, and Eigen under it).
foreach(dep Ceres::ceres Eigen3::Eigen)
  if(TARGET ${dep})
    get_target_property(_inc ${dep} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      set_target_properties(${dep} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
    endif()
  endif()
endforeach()
# GCC 12 false positive in OpenMesh's Property.hh (rig/mesh.h), as on oris_rig.
target_compile_options(oris_fit PRIVATE -Wno-maybe-uninitialized)
