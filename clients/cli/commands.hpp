#pragma once
// Subcommands of the `wheelset` program. Each takes its arguments (after the subcommand name)
// and returns the process exit code; --json prints the result as one JSON document on stdout.

#include <string>
#include <vector>

namespace wheelset::cli {

int runParams(const std::vector<std::string>& args);      // the parameter set with provenance
int runModes(const std::vector<std::string>& args);       // torsion + bending natural frequencies
int runReceptance(const std::vector<std::string>& args);  // receptance table to CSV
int runTrack(const std::vector<std::string>& args);       // rail receptance, both pad presets
int runFrf(const std::vector<std::string>& args);         // vertical wheelset-track FRFs
int runSpectra(const std::vector<std::string>& args);     // response spectra for a roughness
int runForces(const std::vector<std::string>& args);      // contact-force time series
int runCreep(const std::vector<std::string>& args);       // Polach creep curve, adhesion limit
int runStationary(const std::vector<std::string>& args);  // stationary regimes, nominal-torque speed
int runStability(const std::vector<std::string>& args);   // eigenvalues of the linearised drive
int runFreeMotion(const std::vector<std::string>& args);  // nonlinear free motion, limit cycle
int runHopf(const std::vector<std::string>& args);        // Hopf diagram over a damping degree
int runForced(const std::vector<std::string>& args);      // forced response at an operating point
int runMotor(const std::vector<std::string>& args);       // converter-fed motor: torque-speed family
int runCampbell(const std::vector<std::string>& args);    // Campbell diagram: modes against 6 f1, 12 f1
int runStartUp(const std::vector<std::string>& args);     // start-up at the adhesion limit (time domain)
int runBifurcation(const std::vector<std::string>& args); // continuation: regime, Hopf points, limit cycles
int runOptimise(const std::vector<std::string>& args);    // design optimisation (Ipopt)
int runPareto(const std::vector<std::string>& args);      // Pareto front of two outputs (Ipopt)
int runStudy(const std::vector<std::string>& args);       // design study: grid or Latin hypercube
int runIdentify(const std::vector<std::string>& args);    // identification from measurement files (Ceres)
std::string identifyUsage();                              // `identify --help` text
int runJob(const std::vector<std::string>& args);         // server jobs: start, watch, get, rerun, list, cancel
int runOutputs(const std::vector<std::string>& args);     // every named output: unit, meaning, cost
std::string outputsUsage();                               // `outputs --help` text
int runServerInfo(const std::vector<std::string>& args);  // a server's versions and budgets beside this client's
std::string serverInfoUsage();                            // `server-info --help` text
int runCalibrate(const std::vector<std::string>& args);   // reference set fitted to the published figures
std::string calibrateUsage();                             // `calibrate --help` text
int runCompare(const std::vector<std::string>& args);     // every output of several cases side by side
std::string compareUsage();                               // `compare --help` text

}  // namespace wheelset::cli
