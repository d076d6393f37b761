// depvr cohort: a thin front over the Snakemake workflow of Applications/Cohort (issue 25). It
// finds the workflow (install prefix or source tree), checks the dataset, and execs snakemake
// with the configuration; the work itself is Snakemake's and depvr's other commands'.
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrError.h"
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <pwd.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace depvr
{
namespace
{
const char * kCohortUsage = R"(usage: depvr cohort run DATASET --out DERIV [options] [-- SNAKEMAKE_ARGS...]
       depvr cohort simulate N OUT [--factor F] [--pet-voxel MM] [--fwhm MM] [--seed S]

run: the cohort workflow (Snakemake) over a BIDS-style DATASET (sub-*/[ses-*/]anat/*_T1w.nii[.gz],
sub-*/[ses-*/]pet/*_pet.nii[.gz]) or a CSV manifest: per subject register, render the study scene's
views, slices at a cursor, picks at landmarks; per cohort DERIV/derivatives/depvr/report.html.
  --out DIR         output folder (derivatives/depvr/... goes under it); required
  --cores N         cores Snakemake may use (default: all)
  --profile P       Snakemake profile: a folder, or a name shipped with depvr (slurm)
  --keep-going      go on with the other subjects when one fails (listed in the report)
  --scene FILE      study scene JSON (render options; "cohort": views, cursor, landmarks, subjects)
  --manifest FILE   CSV: subject,reference,dependent[,transform][,true_transform]
  --register-args A extra 'depvr register' options, one string (e.g. "--samples 20000")
  -- ...            the rest goes to snakemake as is (e.g. -- --dry-run)
simulate: a synthetic BIDS cohort of N subjects from Debian's mricron templates (T1 block-averaged
by F, simulated FDG-PET with its own seed, misalignment and hypometabolism; true transforms).
Environment: DEPVR_COHORT_WORKFLOW (the workflow folder), SNAKEMAKE, DEPVR_PYTHON (executables).
)";

bool
IsFile(const std::string & p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool
IsDirectory(const std::string & p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string
Absolute(const std::string & p)
{
  char buffer[PATH_MAX];
  if (::realpath(p.c_str(), buffer))
    return buffer;
  if (!p.empty() && p[0] == '/')
    return p;
  if (::getcwd(buffer, sizeof buffer))
    return std::string(buffer) + "/" + p;
  return p;
}

std::string
Executable()
{
  char buffer[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0)
    return "depvr";
  buffer[n] = '\0';
  return buffer;
}

/** The workflow folder: $DEPVR_COHORT_WORKFLOW, the install prefix's share/depvr/cohort beside
 * bin/, or the source tree this executable was built from. */
std::string
FindWorkflow()
{
  if (const char * env = std::getenv("DEPVR_COHORT_WORKFLOW"))
  {
    if (!IsFile(std::string(env) + "/Snakefile"))
      throw UserError("cohort", std::string("DEPVR_COHORT_WORKFLOW=") + env + " has no Snakefile");
    return Absolute(env);
  }
  const std::string exe = Executable();
  const std::string bin = exe.substr(0, exe.find_last_of('/'));
  const std::string installed = bin + "/../share/depvr/cohort";
  if (IsFile(installed + "/Snakefile"))
    return Absolute(installed);
#ifdef DEPVR_COHORT_SOURCE_DIR
  if (IsFile(std::string(DEPVR_COHORT_SOURCE_DIR) + "/Snakefile"))
    return DEPVR_COHORT_SOURCE_DIR;
#endif
  throw UserError("cohort", "the workflow is not installed (no " + installed +
                              "/Snakefile; set DEPVR_COHORT_WORKFLOW to Applications/Cohort)");
}

/** An executable on PATH, or "". */
std::string
FindOnPath(const std::string & name)
{
  if (name.find('/') != std::string::npos)
    return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char * path = std::getenv("PATH");
  std::string rest = path ? path : "";
  std::size_t start = 0;
  while (start <= rest.size())
  {
    const auto colon = rest.find(':', start);
    const std::string dir = rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (IsFile(candidate) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (colon == std::string::npos)
      break;
    start = colon + 1;
  }
  return "";
}

/** Runs argv and waits: its exit status (the child's stderr is ours, so its error line shows). */
int
RunChild(const std::vector<std::string> & argv)
{
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw UserError("cohort", std::string("cannot start ") + argv[0] + ": " + std::strerror(errno));
  if (pid == 0)
  {
    std::vector<char *> a;
    for (const auto & s : argv)
      a.push_back(const_cast<char *>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
  {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

[[noreturn]] void
Exec(const std::vector<std::string> & argv)
{
  std::cout.flush();
  std::cerr.flush();
  std::vector<char *> a;
  for (const auto & s : argv)
    a.push_back(const_cast<char *>(s.c_str()));
  a.push_back(nullptr);
  ::execv(a[0], a.data());
  throw UserError("cohort", std::string("cannot run ") + argv[0] + ": " + std::strerror(errno));
}

/** The helpers' interpreter: $DEPVR_PYTHON, else Debian's /usr/bin/python3 (the one Snakemake
 * runs on), else python3 on PATH; the helpers use the standard library only. */
std::string
Python()
{
  if (const char * env = std::getenv("DEPVR_PYTHON"))
    if (*env)
      return env;
  if (::access("/usr/bin/python3", X_OK) == 0)
    return "/usr/bin/python3";
  const std::string python = FindOnPath("python3");
  if (python.empty())
    throw UserError("cohort", "python3 not found on PATH (the workflow's helpers need it)");
  return python;
}

int
RunCohortRun(const std::vector<std::string> & args)
{
  std::vector<std::string> ours, extra;
  bool afterDashes = false;
  for (const auto & a : args)
  {
    if (!afterDashes && a == "--")
      afterDashes = true;
    else
      (afterDashes ? extra : ours).push_back(a);
  }
  std::string dataset, out, profile, scene, manifest, registerArgs;
  unsigned int cores = 0;
  bool keepGoing = false;
  CLI::App app("Run the cohort workflow (Snakemake) over a dataset; see 'depvr cohort --help'.", "depvr cohort run");
  app.add_option("dataset", dataset, "BIDS-style folder (sub-*/anat/*_T1w.nii[.gz], sub-*/pet/*_pet.nii[.gz])");
  app.add_option("--out", out, "output folder: derivatives/depvr/... goes under it")->required();
  app.add_option("--cores", cores, "cores Snakemake may use (0: all)")->capture_default_str();
  app.add_option("--profile", profile, "Snakemake profile: a folder, or a name shipped with depvr (slurm)");
  app.add_flag("--keep-going", keepGoing, "go on with the other subjects when one fails");
  app.add_option("--scene", scene, "study scene JSON");
  app.add_option("--manifest", manifest, "CSV manifest: subject,reference,dependent[,transform][,true_transform]");
  app.add_option("--register-args", registerArgs, "extra 'depvr register' options, one string");
  if (!ParseArguments(app, ours))
    return kExitSuccess;
  if (dataset.empty() && manifest.empty())
    throw UserError("cohort run", "no DATASET (a BIDS-style folder) and no --manifest");
  if (!dataset.empty() && !IsDirectory(dataset))
    throw UserError(dataset, "no such dataset folder");
  if (!manifest.empty() && !IsFile(manifest))
    throw UserError("--manifest", manifest + ": no such file");
  if (!scene.empty() && !IsFile(scene))
    throw UserError("--scene", scene + ": no such file");
  const std::string workflow = FindWorkflow();
  const char * snakemakeEnv = std::getenv("SNAKEMAKE");
  const std::string snakemake = FindOnPath(snakemakeEnv && *snakemakeEnv ? snakemakeEnv : "snakemake");
  if (snakemake.empty())
    throw UserError("cohort run", "snakemake not found on PATH (Debian: apt-get install snakemake)");
  // The subjects and the study scene, checked before Snakemake starts: one line and exit 2.
  std::vector<std::string> check{ Python(), workflow + "/scripts/cohort_dataset.py", "--check",
                                  dataset.empty() ? std::string() : Absolute(dataset) };
  if (!manifest.empty())
  {
    check.push_back("--manifest");
    check.push_back(Absolute(manifest));
  }
  if (!scene.empty())
  {
    check.push_back("--scene");
    check.push_back(Absolute(scene));
  }
  if (RunChild(check) != 0)
    return kExitUsage;
  if (!profile.empty() && profile.find('/') == std::string::npos && IsDirectory(workflow + "/profiles/" + profile))
    profile = workflow + "/profiles/" + profile;
  if (!profile.empty() && !IsDirectory(profile))
    throw UserError("--profile", profile + ": no such profile folder (shipped: slurm)");
  if (::mkdir(out.c_str(), 0777) != 0 && errno != EEXIST)
    throw UserError("--out", out + ": " + std::strerror(errno));
  if (!IsDirectory(out))
    throw UserError("--out", out + ": not a folder");
  // Snakemake's Slurm executor reads $USER (KeyError where it is unset, as in some CI).
  if (!std::getenv("USER"))
  {
    if (const passwd * pw = ::getpwuid(::getuid()))
      ::setenv("USER", pw->pw_name, 0);
  }
  std::vector<std::string> argv{ snakemake, "--snakefile", workflow + "/Snakefile", "--directory", Absolute(out),
                                 "--cores",
                                 cores ? std::to_string(cores) : std::to_string(std::max(1u, std::thread::hardware_concurrency())) };
  argv.push_back("--config");
  argv.push_back("dataset=" + (dataset.empty() ? std::string() : Absolute(dataset)));
  argv.push_back("depvr=" + Executable());
  if (!manifest.empty())
    argv.push_back("manifest=" + Absolute(manifest));
  if (!scene.empty())
    argv.push_back("scene=" + Absolute(scene));
  if (!registerArgs.empty())
    argv.push_back("register_args=" + registerArgs);
  if (!profile.empty())
  {
    argv.push_back("--profile");
    argv.push_back(Absolute(profile));
  }
  if (keepGoing)
    argv.push_back("--keep-going");
  argv.insert(argv.end(), extra.begin(), extra.end());
  Exec(argv);
}

int
RunCohortSimulate(const std::vector<std::string> & args)
{
  for (const auto & a : args)
    if (a == "--help" || a == "-h")
    {
      std::cout << kCohortUsage;
      return kExitSuccess;
    }
  if (args.size() < 2)
    throw UserError("cohort simulate", "needs N and OUT (depvr cohort simulate N OUT)");
  const std::string workflow = FindWorkflow();
  std::vector<std::string> argv{ Python(), workflow + "/scripts/simulate_cohort.py" };
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("--depvr");
  argv.push_back(Executable());
  const int status = RunChild(argv);
  return status == 0 ? kExitSuccess : (status == 2 ? kExitUsage : kExitInternalError);
}
} // namespace

int
RunCohort(const std::vector<std::string> & args)
{
  if (args.empty() || args[0] == "--help" || args[0] == "-h")
  {
    std::cout << kCohortUsage;
    if (args.empty())
      throw UserError("cohort", "no subcommand (run or simulate)");
    return kExitSuccess;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "run")
    return RunCohortRun(rest);
  if (args[0] == "simulate")
    return RunCohortSimulate(rest);
  throw UserError("cohort", "unknown subcommand '" + args[0] + "' (expected run or simulate)");
}

} // namespace depvr
