// reproduce: runs the ensembles the paper's figures need (resumable, on OpenMP threads and MPI
// ranks), then writes figures/figN.json, a PNG per figure and REPORT.md (the paper's claims
// next to ours). Exit codes: 0 done, 2 bad input, 3 internal error.
#include "campaign.hpp"
#include "dirty_tree.hpp"
#include "figures.hpp"
#include "program/program.hpp"
#include "realization_file.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <nlohmann/json.hpp>

#ifdef GFDR_WITH_MPI
#include <mpi.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>

namespace gfdr::reproduce {
namespace {

// The planning rate in events per second per thread, for estimates before a campaign's runs/
// measure it: two threads on a 2-core machine, on the N = 500 preview columns and on the
// N = 5000 paper columns at g = 1e-3 (slower: their state does not fit the cache).
double events_per_thread_second(CampaignScale scale) {
    return scale == CampaignScale::paper ? 2.2e6 : 3.5e6;
}

bool holds_figure(const std::vector<FigureOutput>& figures, int figure) {
    return std::any_of(figures.begin(), figures.end(),
                       [&](const FigureOutput& f) { return f.figure == figure; });
}

std::string provenance_json(const CampaignOptions& options) {
    const ScaleSizes s = sizes_for(options.scale);
    nlohmann::json j{{"version", version_string()},
                     {"compiler", compiler_string()},
                     {"flags", compile_flags()},
                     {"scale", to_string(options.scale)},
                     {"seed", options.seed},
                     {"particles", s.particles},
                     {"width", s.width},
                     {"groups", s.groups},
                     {"stationary_realizations", s.stationary_realizations},
                     {"step_realizations_per_sign", s.step_realizations},
                     {"relative_step", s.relative_step},
                     {"small_step", s.small_step},
                     {"large_step", s.large_step},
                     {"large_step_realizations_per_sign", s.large_step_realizations},
                     {"record_time_scales", static_cast<double>(s.segment_samples * s.segments) /
                                                s.samples_per_time_scale}};
    return j.dump();
}

// Events of every master trajectory and realization file the chosen figures use.
double campaign_events(const CampaignOptions& options) {
    double events = 0.0;
    for (const SceneNeeds& n : campaign_needs(options.scale, options.figures)) {
        events += read_base_state(options.out, n.name).events;
        double files = 0.0;
        bool all_there = true;
        for (const auto& [kind, count] : realization_counts(n))
            for (int i = 0; i < count; ++i)
                if (const auto r = read_realization(realization_path(options.out, n.name, kind, i)))
                    files += static_cast<double>(r->counts_end.events);
                else
                    all_there = false;
        // A scene whose realizations are gone counts those its kept result was reduced from.
        const auto kept = all_there ? std::nullopt : read_fig11_result(options, n.name);
        events += kept ? number_or_nan(kept->at("events")) : files;
    }
    return events;
}

// Which builds wrote the folder (any with uncommitted changes named), the seed and how errors
// and agreement are decided.
void report_provenance(std::ostringstream& md, const CampaignOptions& options,
                       const ScaleSizes& s) {
    std::vector<std::string> written_by{version_string()};
    if (std::ifstream in(options.out + "/versions.json"); in) {
        const auto list = nlohmann::json::parse(in, nullptr, false);
        if (list.is_array() && !list.empty()) {
            written_by.clear();
            for (const auto& v : list) written_by.push_back(v.get<std::string>());
        }
    }
    std::string versions;
    for (const std::string& v : written_by) versions += (versions.empty() ? "" : ", ") + v;
    if (const auto dirty = dirty_versions(written_by); !dirty.empty()) {
        md << "**Uncommitted code wrote part of this folder:** version(s)";
        for (const std::string& v : dirty) md << " " << v;
        md << ". Realization files do not record their version, so the results these touched "
              "cannot be told apart: they are to be rerun from a committed version (a build "
              "with uncommitted changes needs --allow-dirty to write here).\n\n";
    }
    md << "Seed " << options.seed << ", written by version(s) " << versions
       << ". Errors are standard errors from the spread over " << s.groups
       << " independent groups of realizations (each group branches from its own state of one "
          "master "
          "trajectory, "
       << s.ladder_spacing
       << " c/g apart). Agreement: |ours - paper| < 3 errors for "
          "numbers; chi^2 p-value > 1e-3 for relations.\n\n";
}

// The paper's claims next to ours, one row each.
void report_claims(std::ostringstream& md, const std::vector<FigureOutput>& figures) {
    md << "| figure | claim | paper | ours | error | agree | criterion "
          "|\n|---|---|---|---|---|---|---|\n";
    int agree = 0, total = 0;
    for (const FigureOutput& f : figures)
        for (const Claim& c : f.claims) {
            char ours[32], error[32];
            std::snprintf(ours, sizeof ours, "%.4g", c.ours);
            std::snprintf(error, sizeof error, "%.2g", c.error);
            md << "| " << c.figure << " | " << c.claim << " | " << c.paper << " | " << ours << " | "
               << (c.error > 0 ? error : "") << " | " << (c.agree ? "agree" : "**disagree**")
               << " | " << c.criterion << " |\n";
            agree += c.agree;
            ++total;
        }
    md << "\n" << agree << " of " << total << " claims agree.\n\n";
}

// What was taken from elsewhere than the realizations now in the folder.
void report_kept(std::ostringstream& md, const std::vector<FigureOutput>& figures,
                 const std::vector<FigureOutput>& earlier) {
    for (const FigureOutput& f : earlier) {
        const auto& provenance = f.data.value("provenance", nlohmann::json::object());
        md << "Figure " << f.figure
           << ": kept as an earlier reduction of this folder wrote it (version "
           << provenance.value("version", std::string("?"))
           << "; --keep-earlier: its realizations are not in the folder now).\n\n";
    }
    // The restitutions a figure took from elsewhere than its realizations, with their builds.
    auto taken = [&](const std::string& key, const std::string& from) {
        for (const FigureOutput& f : figures)
            if (f.data.contains(key)) {
                md << "Figure " << f.figure << ": " << from << ":";
                for (const auto& entry : f.data[key])
                    md << " r = " << entry.at("restitution").get<double>() << " (reduced by "
                       << entry.at("version").get<std::string>() << ")";
                md << ".\n\n";
            }
    };
    taken("from_kept_results", "from the results kept in their scene folders (scenes/*/fig11.json; "
                               "their realization files are not in this folder or are incomplete)");
    taken("from_earlier_reduction",
          "kept from an earlier reduction of this folder (its figures/fig11.json; --keep-earlier: "
          "their realizations are incomplete in the folder now and no result of them is kept in "
          "their scene folders)");
}

// An interim report (--report-only) says what it leaves out.
void report_interim(std::ostringstream& md, const CampaignOptions& options,
                    const std::vector<FigureOutput>& figures,
                    const std::vector<FigureOutput>& earlier) {
    if (!options.report_only) return;
    std::string missing;
    for (int figure = 1; figure <= 11; ++figure) {
        if (wants_figure(options.figures, figure) && !holds_figure(figures, figure))
            missing += (missing.empty() ? "" : ", ") + std::to_string(figure);
    }
    md << "INTERIM (--report-only): reduced from the realizations present; ";
    md << (!missing.empty() ? "not reduced, ensembles incomplete: figure(s) " + missing
           : earlier.empty()
               ? std::string("every requested figure is complete")
               : std::string("every requested figure is reduced or kept from an earlier "
                             "reduction (above)"));
    for (const FigureOutput& f : figures)
        if (f.data.contains("pending")) {
            md << "; figure " << f.figure << " without r =";
            for (const auto& r : f.data["pending"]) md << " " << r.get<double>();
        }
    md << ".\n\n";
}

// The figures and each scene's stationarity check.
void report_scenes(std::ostringstream& md, const CampaignOptions& options,
                   const std::vector<FigureOutput>& figures) {
    md << "Figures: ";
    for (const FigureOutput& f : figures)
        md << "[fig" << f.figure << "](fig" << f.figure << ".png) ";
    md << "\n\nStationarity of each scene (two check windows, drift z-scores of K and Z): see "
          "scenes/*/base.json.\n";
    for (const SceneNeeds& n : campaign_needs(options.scale, options.figures)) {
        BaseState b;
        try {
            b = read_base_state(options.out, n.name);
        } catch (const NotComputedYet&) {
            if (!options.report_only) throw;
            md << "- " << n.name << ": stationary state not reached yet\n";
            continue;
        }
        char line[256];
        std::snprintf(line, sizeof line,
                      "- %s: c/g = %.1f, K = %.4g, Z = %.1f, drift z (K, Z) = (%.2f, %.2f), %s "
                      "after %d check%s\n",
                      n.name.c_str(), b.time_scale, b.kinetic, b.height, b.kinetic_drift_z,
                      b.height_drift_z, b.stationary ? "stationary" : "NOT stationary",
                      b.check_attempts, b.check_attempts > 1 ? "s" : "");
        md << line;
    }
}

std::string report(const CampaignOptions& options, const std::vector<FigureOutput>& figures,
                   const std::vector<FigureOutput>& earlier) {
    std::ostringstream md;
    const ScaleSizes s = sizes_for(options.scale);
    md << "# Reproduction of Wakou & Isobe: " << to_string(options.scale) << " scale\n\n";
    if (options.scale == CampaignScale::preview)
        md << "PREVIEW: N = " << s.particles << ", L = " << s.width
           << " (the paper's N_z = 50, hence its Lambda for each r, in a narrower column) with "
              "small ensembles ("
           << s.stationary_realizations << " stationary realizations, " << s.step_realizations
           << " step realizations per sign). Disagreements here may be finite-size or statistical; "
              "the paper "
              "scale decides.\n\n";
    report_provenance(md, options, s);
    report_claims(md, figures);
    report_kept(md, figures, earlier);
    report_interim(md, options, figures, earlier);
    report_scenes(md, options, figures);
    return md.str();
}

// Timings apart from the results, which must not depend on them. A campaign is often run in
// several sittings (killed, resumed, extended by figures): every completed run is appended, and
// the events of every file the run's figures use are summed, so the cost of what they read is
// known however it was reached.
void write_timings(const CampaignOptions& options, const CampaignTotals& totals,
                   const std::vector<int>& figures) {
    const std::string& out = options.out;
    nlohmann::json timings;
    if (std::ifstream in(out + "/timings.json"); in)
        timings = nlohmann::json::parse(in, nullptr, false);
    if (!timings.is_object()) timings = nlohmann::json::object();
    if (!timings.contains("runs")) {
        nlohmann::json earlier = timings; // a campaign of an older build: its single run
        timings = {{"runs", nlohmann::json::array()}};
        if (!earlier.empty()) timings["runs"].push_back(earlier);
    }
    timings["runs"].push_back(
        {{"version", version_string()},
         {"figures", figures},
         {"wall_seconds", totals.wall_seconds},
         {"events_this_run", totals.events},
         {"tasks_run", totals.tasks_run},
         {"tasks_skipped", totals.tasks_skipped},
         {"threads", options.threads},
         {"ranks", options.ranks},
         {"events_per_second", totals.events / std::max(totals.wall_seconds, 1e-9)}});
    double wall_seconds = 0.0;
    for (const auto& run : timings["runs"]) wall_seconds += run.value("wall_seconds", 0.0);
    timings["completed_runs_wall_seconds"] = wall_seconds;
    timings["campaign_events"] = campaign_events(options);
    write_file_atomically(out + "/timings.json", timings.dump(1) + "\n");
}

// The folder's figures/figN.json from an earlier reduction, as written then, with its claims
// (held in figN.json; for a figN.json without them, from the folder's claims.json:
// docs/CHANGELOG.md); nullopt if there is none.
std::optional<FigureOutput> earlier_figure(const CampaignOptions& options, int figure) {
    const std::string folder = options.out + "/figures/";
    const std::string path = folder + "fig" + std::to_string(figure) + ".json";
    std::ifstream in(path);
    if (!in) return std::nullopt;
    FigureOutput f;
    f.figure = figure;
    try {
        f.data = nlohmann::json::parse(in);
        nlohmann::json claims = nlohmann::json::array();
        if (!f.data.contains("claims"))
            if (std::ifstream list(folder + "claims.json"); list)
                claims = nlohmann::json::parse(list);
        for (const auto& c : f.data.contains("claims") ? f.data.at("claims") : claims)
            if (c.at("figure") == figure) f.claims.push_back(claim_from_json(c));
    } catch (const nlohmann::json::exception& e) {
        throw ConfigError(path + " (or claims.json): not as reproduce wrote it (" +
                          std::string(e.what()) + ")");
    }
    return f;
}

// The requested figures that `reduced` lacks but the folder's figures/ holds from an earlier
// reduction.
std::vector<FigureOutput> earlier_figures(const CampaignOptions& options,
                                          const std::vector<FigureOutput>& reduced) {
    std::vector<FigureOutput> earlier;
    for (int figure = 1; figure <= 11; ++figure)
        if (wants_figure(options.figures, figure) && !holds_figure(reduced, figure))
            if (auto f = earlier_figure(options, figure)) earlier.push_back(std::move(*f));
    return earlier;
}

nlohmann::json claims_json(const std::vector<Claim>& claims) {
    nlohmann::json list = nlohmann::json::array();
    for (const Claim& c : claims) list.push_back(to_json(c));
    return list;
}

// figN.json of each reduced figure (with its provenance and claims) and the files it keeps;
// an earlier figure from before figN.json held its claims gets them, provenance unchanged (a
// later reduction of other figures rewrites claims.json without them).
void write_figure_files(const std::string& out, const std::vector<FigureOutput>& outputs,
                        const std::vector<FigureOutput>& earlier, const std::string& provenance) {
    for (const FigureOutput& f : outputs) {
        nlohmann::json data = f.data;
        data["provenance"] = nlohmann::json::parse(provenance);
        data["claims"] = claims_json(f.claims); // so that it can be kept alone (--keep-earlier)
        write_file_atomically(out + "/figures/fig" + std::to_string(f.figure) + ".json",
                              data.dump(1) + "\n");
        for (const auto& [path, result] : f.kept_files)
            write_file_atomically(path, result.dump(1) + "\n");
    }
    for (const FigureOutput& f : earlier)
        if (!f.data.contains("claims")) {
            nlohmann::json data = f.data;
            data["claims"] = claims_json(f.claims);
            write_file_atomically(out + "/figures/fig" + std::to_string(f.figure) + ".json",
                                  data.dump(1) + "\n");
        }
}

// The figures, claims, report and plots of what the folder holds; after a run that computed
// something (`totals`) also its timings. `keep_earlier`: requested figures that cannot be
// reduced keep what an earlier reduction of the folder wrote (REPORT.md says so).
int write_outputs(const CampaignOptions& options, const CampaignTotals* totals,
                  const std::vector<int>& figures, bool no_plots, bool keep_earlier = false) {
    const std::string& out = options.out;
    auto outputs = reduce_figures(options);
    if (keep_earlier)
        for (FigureOutput& f : outputs)
            if (f.figure == 11 && f.data.contains("pending"))
                if (const auto e = earlier_figure(options, 11)) carry_earlier_fig11(f, *e);
    const auto earlier =
        keep_earlier ? earlier_figures(options, outputs) : std::vector<FigureOutput>{};
    if (outputs.empty() && earlier.empty())
        throw ConfigError(out + ": no requested figure has complete ensembles");
    std::error_code error;
    std::filesystem::create_directories(out + "/figures", error);
    if (error)
        throw ConfigError(out + "/figures: cannot create the output folder (" + error.message() +
                          ")");
    write_figure_files(out, outputs, earlier, provenance_json(options));
    std::vector<FigureOutput> all = outputs;
    all.insert(all.end(), earlier.begin(), earlier.end());
    std::stable_sort(all.begin(), all.end(), [](const FigureOutput& a, const FigureOutput& b) {
        return a.figure < b.figure;
    });
    nlohmann::json claims = nlohmann::json::array();
    for (const FigureOutput& f : all)
        for (const Claim& c : f.claims) claims.push_back(to_json(c));
    write_file_atomically(out + "/figures/claims.json", claims.dump(1) + "\n");
    write_file_atomically(out + "/figures/REPORT.md", report(options, all, earlier));
    if (totals) write_timings(options, *totals, figures);
    if (!no_plots) {
        if (program::run_script("plot_figures.py", {out + "/figures"}, false) != 0) {
            std::cerr << "reproduce: plotting failed (plot_figures.py beside the program, on "
                      << out << "/figures)\n";
            return 3;
        }
    }
    if (!options.quiet && totals)
        std::fprintf(stderr,
                     "[reproduce] done: %.3g events in %.0f s (%d tasks run, %d found done); "
                     "%s/figures/REPORT.md\n",
                     totals->events, totals->wall_seconds, totals->tasks_run, totals->tasks_skipped,
                     out.c_str());
    return 0;
}

// The command line: the campaign's options and what to do with it.
struct CommandLine {
    std::string scale = "preview", out = "reproduce_out";
    std::vector<int> figures;
    CampaignOptions options;
    bool no_plots = false, keep_earlier = false, status = false, allow_dirty = false;
};

std::optional<int> parse_command_line(int argc, char** argv, CommandLine& c) {
    CLI::App app{"Reproduce the figures and claims of Wakou & Isobe"};
    app.add_option("--scale", c.scale,
                   "preview (< 30 min on 2 cores), paper, or tiny (seconds, for tests)")
        ->check(CLI::IsMember({"preview", "paper", "tiny"}));
    app.add_option("--figure", c.figures, "figure number 1..11 (repeatable; default all)")
        ->check(CLI::Range(1, 11));
    app.add_option("--out", c.out, "campaign folder (resumes what is in it)");
    app.add_option("--threads", c.options.threads, "OpenMP threads per process")
        ->check(CLI::Range(1, 1024));
    app.add_option("--seed", c.options.seed, "seed of every stream");
    app.add_flag("--quiet", c.options.quiet, "no progress on stderr");
    program::add_version_flag(app);
    app.add_flag("--no-plots", c.no_plots, "write the JSON and REPORT.md only");
    app.add_flag("--report-only", c.options.report_only,
                 "run nothing: reduce the realizations present (an interim report; figures with "
                 "incomplete ensembles are left out, Fig. 11 keeps the complete restitutions)");
    app.add_flag("--keep-earlier", c.keep_earlier,
                 "with --report-only: a requested figure that cannot be reduced keeps the "
                 "figN.json and claims an earlier reduction wrote into the folder (REPORT.md "
                 "names it)");
    app.add_flag("--allow-dirty", c.allow_dirty,
                 "let a build with uncommitted changes write into a paper-scale campaign "
                 "(REPORT.md names its version)");
    app.add_flag("--status", c.status,
                 "run nothing: print what is done and what is left of the campaign in --out, "
                 "per scene, with the events left and the hours they take at the planning rate "
                 "on --threads threads");
    return program::parse(app, argc, argv, "reproduce");
}

// A campaign folder belongs to one scale and seed: mixing would silently combine ensembles.
void check_stamp(const std::string& stamp_path, const nlohmann::json& stamp) {
    if (!std::filesystem::exists(stamp_path)) return;
    std::ifstream in(stamp_path);
    const auto existing = nlohmann::json::parse(in, nullptr, false);
    // A value that did not parse compares neither equal nor unequal: test it first.
    if (existing.is_discarded())
        throw ConfigError(stamp_path +
                          ": not a campaign stamp (not valid JSON); repair it or choose another "
                          "--out");
    if (existing != stamp)
        throw ConfigError(stamp_path + " holds a campaign with " + existing.dump() +
                          "; --scale/--seed must match it (or choose another --out)");
}

// A campaign resumed by another build mixes that build's realizations in: keep the list.
void record_version(const std::string& out) {
    const std::string versions_path = out + "/versions.json";
    nlohmann::json versions = nlohmann::json::array();
    if (std::ifstream in(versions_path); in) versions = nlohmann::json::parse(in, nullptr, false);
    if (!versions.is_array()) versions = nlohmann::json::array();
    if (std::find(versions.begin(), versions.end(), version_string()) == versions.end())
        versions.push_back(version_string());
    write_file_atomically(versions_path, versions.dump() + "\n");
}

// What the whole campaign costs at the planning rate, before it starts.
void print_campaign_cost(const CampaignOptions& options, const std::string& scale,
                         const std::vector<int>& figures, int ranks) {
    const auto needs = campaign_needs(options.scale, figures);
    const ScaleSizes s = sizes_for(options.scale);
    double time_scales = 0, events = 0;
    for (const SceneNeeds& n : needs) {
        double scene_time_scales =
            s.equilibration + 2 * s.check_window + (s.groups - 1) * s.ladder_spacing;
        for (const auto& [kind, count] : realization_counts(n))
            scene_time_scales +=
                count * (s.decorrelation + record_samples(s, kind) / s.samples_per_time_scale);
        time_scales += scene_time_scales;
        events += scene_time_scales * s.particles *
                  guessed_events_per_time_scale(n.restitution, n.gravity, s.particles / s.width);
    }
    const double cpu_seconds = events / events_per_thread_second(options.scale);
    std::fprintf(stderr,
                 "[reproduce] %s scale: %zu scenes, %.3g c/g of simulated time, ~%.2g events, "
                 "estimated %.2g CPU hours for the whole campaign (%.2g h of wall time on %d "
                 "threads x %d ranks; the ETA below counts what is left)\n",
                 scale.c_str(), needs.size(), time_scales, events, cpu_seconds / 3600,
                 cpu_seconds / 3600 / (options.threads * ranks), options.threads, ranks);
}

// --status: what the campaign in options.out holds and what is left, on rank 0.
int print_status(const CampaignOptions& options, const std::string& stamp_path, bool keep_earlier) {
    if (options.report_only || keep_earlier)
        throw ConfigError("--status: not with --report-only or --keep-earlier");
    if (!std::filesystem::exists(stamp_path))
        throw ConfigError("--status: " + stamp_path + " is missing (no campaign in " + options.out +
                          ")");
    if (options.rank != 0) return 0;
    const double rate = events_per_thread_second(options.scale) * options.threads * options.ranks;
    std::printf("%s", campaign_status(options, rate,
                                      "the planning rate per thread x " +
                                          std::to_string(options.threads) + " threads x " +
                                          std::to_string(options.ranks) + " ranks")
                          .c_str());
    return 0;
}

int run(int argc, char** argv, int rank, int ranks, const std::function<void()>& barrier,
        const std::function<double(double)>& sum_over_ranks) {
    CommandLine c;
    if (const auto code = parse_command_line(argc, argv, c)) return *code;
    CampaignOptions& options = c.options;
    const std::string &scale = c.scale, &out = c.out;
    const std::vector<int>& figures = c.figures;
    const bool no_plots = c.no_plots, keep_earlier = c.keep_earlier, status = c.status,
               allow_dirty = c.allow_dirty;
    options.scale = scale == "paper"  ? CampaignScale::paper
                    : scale == "tiny" ? CampaignScale::tiny
                                      : CampaignScale::preview;
    options.figures = figures;
    options.out = out;
    options.rank = rank;
    options.ranks = ranks;
    options.barrier = barrier;
    options.sum_over_ranks = sum_over_ranks;
    const std::string stamp_path = out + "/campaign.json";
    const nlohmann::json stamp{{"scale", scale}, {"seed", options.seed}};
    check_stamp(stamp_path, stamp);
    if (!status)
        if (const auto refusal = dirty_tree_refusal(options.scale, version_string(), allow_dirty))
            throw ConfigError(*refusal);
    if (status) return print_status(options, stamp_path, keep_earlier);
    if (options.report_only) {
        if (!std::filesystem::exists(stamp_path))
            throw ConfigError("--report-only: " + stamp_path + " is missing (no campaign in " +
                              out + ")");
        if (rank != 0) return 0;
        return write_outputs(options, nullptr, figures, no_plots, keep_earlier);
    }
    if (keep_earlier) throw ConfigError("--keep-earlier: only with --report-only");
    try {
        std::filesystem::create_directories(out);
    } catch (const std::filesystem::filesystem_error& e) {
        throw ConfigError("--out " + out + ": cannot create the campaign folder (" +
                          e.code().message() + ")");
    }
    barrier();
    if (rank == 0) {
        write_file_atomically(stamp_path, stamp.dump() + "\n");
        record_version(out);
    }
    if (!options.quiet && rank == 0) print_campaign_cost(options, scale, figures, ranks);
    const CampaignTotals totals = run_campaign(options);
    if (rank != 0) return 0;
    return write_outputs(options, &totals, figures, no_plots);
}

} // namespace
} // namespace gfdr::reproduce

int main(int argc, char** argv) {
    int rank = 0, ranks = 1;
#ifdef GFDR_WITH_MPI
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    const auto barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
    const auto sum_over_ranks = [](double x) {
        double sum = 0.0;
        MPI_Allreduce(&x, &sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
        return sum;
    };
#else
    const auto barrier = [] {};
    const auto sum_over_ranks = [](double x) { return x; };
#endif
    const int status = gfdr::program::run("reproduce", [&] {
        return gfdr::reproduce::run(argc, argv, rank, ranks, barrier, sum_over_ranks);
    });
#ifdef GFDR_WITH_MPI
    if (status != 0 && ranks > 1) MPI_Abort(MPI_COMM_WORLD, status);
    MPI_Finalize();
#endif
    return status;
}
