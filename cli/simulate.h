#pragma once

// Shared by the files of `pushlab simulate` (docs/cli.md, docs/methods.md 6).

#include <string>

#include "pushlab/learn/simulator.h"

namespace pushlab {

// rbfn_mse.csv: network,units,kernels,sigma,n,mse,n_fit,mse_fit,n_heldout,
// mse_heldout -- mse on all of a network's pushes (the simulator's), then a
// second fit on n_fit pushes tested on the n_heldout others.
std::string rbfn_mse_csv(const SimulatorTraining& training);

// Figures 5.4-5.10. `session` goes into the titles.
// Slices at fixed P_l over (theta, alpha) with the training pushes there
// (Figs. 5.4, 5.9).
void plot_network_slices(const std::string& png_path,
                         const SimulatorTraining& training, int network,
                         const std::string& session);
// The visual network in the push space: R_V along each push direction at
// one P_l (Fig. 5.5) and over all P_l (Fig. 5.6).
void plot_visual_cartesian(const std::string& png_path,
                           const SimulatorTraining& training,
                           const std::string& session);
// All four networks against their training pushes in the order of
// Algorithm 1 (Figs. 5.7, 5.8, 5.10(a)).
void plot_network_sequence(const std::string& png_path,
                           const SimulatorTraining& training,
                           const std::string& session);
// The pk4 distribution against its fitted Gaussian (Fig. 5.10(b)).
void plot_pk4_distribution(const std::string& png_path,
                           const SimulatorTraining& training,
                           const std::string& session);

}  // namespace pushlab
