#The laws of chapters 3 and 4 fitted with honest uncertainty(issue 5):
#straight - line laws and linear maps by least squares, the direction law
#with Ceres.
add_library(pushlab_models bootstrap.cc direction_fit.cc linear_law.cc)
    target_link_libraries(
        pushlab_models PUBLIC pushlab_stats Eigen3::Eigen PRIVATE Ceres::ceres)
