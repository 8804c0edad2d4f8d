// `trigrasp smooth` (the executable trigrasp-smooth, which `trigrasp smooth` runs): the
// smooth-surface baseline, contacts held on analytic patches and moved by Ipopt.
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/batch.h"
#include "app/smooth.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kUsage =
    "usage: trigrasp smooth MESH [--patches FILE] [--assign p1,p2,...] [OPTIONS]\n\n"
    "The smooth-surface baseline: each contact stays on one analytic patch (plane polygon,\n"
    "cylinder, sphere, Bezier patch) and Ipopt maximises Q over the patch parameters. Without\n"
    "--assign, restart r starts from the walker's restart start (the random grasp that passed\n"
    "Thr in `trigrasp plan` with the same options and seed), each contact projected onto its\n"
    "face's patch; with --assign, from random points of the given patches (one id per finger).\n"
    "--patches defaults to NAME.patches.json beside MESH. Writes the grasp as JSON (the fields\n"
    "of `plan`, each contact with patch and initial_patch, and Ipopt's status and iterations per\n"
    "restart); --trace adds every contact's position at each Ipopt iterate of every restart.\n"
    "With --episodes N, seeds S .. S+N-1 go to the JSON Lines file --out (resumable). The\n"
    "walker's options (K, restarts, convergence, step, torque scale, ...) are those of `plan`,\n"
    "so an episode pairs with `trigrasp plan` of the same options and seed; \"walker\" in the\n"
    "record gives that episode's q, seconds, evaluations and best_restart.\n\n";

int RunSmooth(const std::vector<std::string>& argv) {
  app::SmoothSetup setup;
  app::OptionTable options = app::SmoothTable(&setup);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kUsage << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  if (args.positionals().size() != 1) throw InputError("smooth: expected one MESH (see --help)");
  flags.Validate(args);
  return flags.Run([&] {
    const std::string& mesh_path = args.positionals()[0];
    const app::SmoothEpisodes episodes(mesh_path, setup);
    auto episode = [&](std::uint64_t seed, int threads) { return episodes.Run(seed, threads); };
    return app::RunEpisodesOf(setup.output, setup.episode.planner.seed,
                              setup.episode.planner.threads, "smooth " + mesh_path,
                              {mesh_path, episodes.patch_path()}, episode);
  });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunSmooth, argc, argv);
}
