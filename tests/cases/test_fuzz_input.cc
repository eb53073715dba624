// Hostile input: more than 10^4 mutations of valid parameter and particle
// files (truncation, binary garbage, huge and non-finite numbers, negative
// sizes, duplicated, deleted and swapped lines and fields, very long lines,
// unknown subsections). Every one must parse or give a dem::Error — no other
// exception, no crash, no hang. Only the readers run (and the System of a
// particle file that parses), never a simulation. The seed is fixed.

#include <cases/particle_file.h>
#include <cases/scene.h>
#include <cases/triaxial_parameters.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <typeinfo>

namespace fs = std::filesystem;

namespace
{
  using Clock = std::chrono::steady_clock;

  std::string
  read_text(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in) << path;
    return {std::istreambuf_iterator<char>(in), {}};
  }

  void
  write_text(const fs::path &path, const std::string &text)
  {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(text.data(), static_cast<std::streamsize>(text.size()));
  }

  std::vector<std::string>
  split_lines(const std::string &text)
  {
    std::vector<std::string> lines;
    std::string              line;
    std::istringstream       in(text);
    while (std::getline(in, line))
      lines.push_back(line);
    return lines;
  }

  std::string
  join_lines(const std::vector<std::string> &lines)
  {
    std::string text;
    for (const std::string &l : lines)
      text += l + "\n";
    return text;
  }

  /// Deterministic hostile edits of a text file.
  class Mutator
  {
  public:
    explicit Mutator(const std::uint64_t seed)
      : rng(seed)
    {}

    std::string
    mutate(std::string text)
    {
      const int n = 1 + static_cast<int>(below(3)); // 1 to 3 edits
      for (int k = 0; k < n; ++k)
        text = edit(text);
      return text;
    }

  private:
    std::mt19937_64 rng;

    std::size_t
    below(const std::size_t n)
    {
      return n == 0 ? 0 :
                      std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    }

    std::string
    hostile_number()
    {
      static const char *values[] = {
        "1e308",
        "1e400",
        "-1e400",
        "1.7976931348623157e308",
        "nan",
        "NaN",
        "-nan",
        "inf",
        "-inf",
        "Infinity",
        "-0",
        "-0.0",
        "0",
        "-1",
        "-1e-3",
        "1e-400",
        "4.9e-324",
        "2.2250738585072014e-308",
        "99999999999999999999999",
        "-2147483649",
        "4294967296",
        "0x1p3",
        "1e",
        ".",
        "+",
        "",
        " ",
        "1,2",
        "1;2",
        "1 2",
        "auto",
        "true",
        "1e-300",
        "12345678901234567890123456789012345678901234567890"};
      return values[below(std::size(values))];
    }

    std::string
    edit(const std::string &text)
    {
      std::vector<std::string> lines = split_lines(text);
      switch (below(14))
        {
          case 0: // truncation at a random point
            return text.substr(0, below(text.size() + 1));
          case 1: // random bytes over the text
            {
              std::string s = text;
              for (std::size_t k = 1 + below(16); k > 0 && !s.empty(); --k)
                s[below(s.size())] = static_cast<char>(below(256));
              return s;
            }
          case 2: // a block of binary garbage
            {
              std::string garbage;
              for (std::size_t k = 1 + below(200); k > 0; --k)
                garbage += static_cast<char>(below(256));
              std::string s = text;
              s.insert(below(s.size() + 1), garbage);
              return s;
            }
          case 3: // a number replaced by a hostile one
          case 4:
            return replace_number(text, hostile_number());
          case 5: // a negated number (negative sizes)
            return replace_number(text, "", true);
          case 6: // a duplicated line
            if (!lines.empty())
              {
                const std::size_t k = below(lines.size());
                lines.insert(lines.begin() + k, lines[k]);
              }
            return join_lines(lines);
          case 7: // a deleted line
            if (!lines.empty())
              lines.erase(lines.begin() + below(lines.size()));
            return join_lines(lines);
          case 8: // two lines swapped
            if (lines.size() > 1)
              std::swap(lines[below(lines.size())], lines[below(lines.size())]);
            return join_lines(lines);
          case 9: // two fields of a line swapped
            if (!lines.empty())
              {
                std::string &line = lines[below(lines.size())];
                const char   separator =
                  line.find('=') != std::string::npos && below(2) ? '=' : ',';
                std::vector<std::string> fields;
                std::string              field;
                std::istringstream       in(line);
                while (std::getline(in, field, separator))
                  fields.push_back(field);
                if (fields.size() > 1)
                  std::swap(fields[below(fields.size())],
                            fields[below(fields.size())]);
                line.clear();
                for (std::size_t k = 0; k < fields.size(); ++k)
                  line += (k ? std::string(1, separator) : "") + fields[k];
              }
            return join_lines(lines);
          case 10: // empty file, or nothing but blank lines
            return below(2) ? "" : "\n\n  \n";
          case 11: // a very long line
            {
              const std::string long_text(10000 + below(200000),
                                          "x9,;= #"[below(7)]);
              if (lines.empty())
                return long_text;
              std::string &line = lines[below(lines.size())];
              line.insert(below(line.size() + 1), long_text);
              return join_lines(lines);
            }
          case 12: // unknown or badly numbered subsections, stray 'end'
            {
              static const char *blocks[] = {
                "subsection bogus\n  set x = 1\nend",
                "subsection material 9\n  set density = 1\nend",
                "subsection wall 1\nend",
                "subsection wall 0\n  set points = 0,0 ; 1e400,0\nend",
                "subsection scene\nsubsection scene\nend\nend",
                "end",
                "subsection",
                "set = 3",
                "set density",
                "include other.prm",
                "subsection material 0\n  set young modulus = -1\nend",
                "subsection material 99999999999999\nend",
                "disk,0,0,0,0,0,0,1,,,0",
                "ellipse,0,0,0,0,0,0,,1,2,0",
                "disk,0,0,0,0,0,0,1,,,4294967296"};
              lines.insert(lines.begin() + below(lines.size() + 1),
                           blocks[below(std::size(blocks))]);
              return join_lines(lines);
            }
          default: // deeply nested subsections
            {
              std::string       nest;
              const std::size_t depth = 1 + below(2000);
              for (std::size_t k = 0; k < depth; ++k)
                nest += "subsection s\n";
              for (std::size_t k = 0; k < depth - below(2); ++k)
                nest += "end\n";
              return nest + text;
            }
        }
    }

    /// Replaces one number-like token (or negates it).
    std::string
    replace_number(const std::string &text,
                   const std::string &value,
                   const bool         negate = false)
    {
      std::vector<std::pair<std::size_t, std::size_t>> tokens;
      for (std::size_t k = 0; k < text.size();)
        if (std::isdigit(static_cast<unsigned char>(text[k])))
          {
            std::size_t end = k;
            while (end < text.size() &&
                   (std::isdigit(static_cast<unsigned char>(text[end])) ||
                    std::strchr(".eE+-", text[end]) != nullptr))
              ++end;
            tokens.emplace_back(k, end - k);
            k = end;
          }
        else
          ++k;
      if (tokens.empty())
        return text;
      const auto [begin, length] = tokens[below(tokens.size())];
      std::string s              = text;
      if (negate)
        s.insert(begin, "-");
      else
        s.replace(begin, length, value);
      return s;
    }
  };

  /// How a child process ended, by exit status.
  enum Outcome : int
  {
    parsed         = 10,
    parsed_built   = 11,
    refused        = 12,
    other_error    = 13,
    no_explanation = 14
  };

  /// Outcome counts of one kind of input.
  struct Tally
  {
    std::size_t parsed = 0, refused = 0, systems = 0, failed = 0;
    double      slowest      = 0;
    std::size_t slowest_case = 0;
  };

  /// What a child reports of one input.
  struct Record
  {
    std::uint64_t k;
    int           outcome;
    double        seconds;
  };

  /// Child process: inputs `first`..n-1 in turn (the mutations are
  /// replayed from the seed so that the sequence is always the same).
  [[noreturn]] void
  run_inputs(const std::string                              &seed,
             const fs::path                                 &path,
             const std::size_t                               first,
             const std::size_t                               n,
             const std::uint64_t                             rng_seed,
             const std::function<void(std::size_t, bool &)> &parse,
             const int                                       out)
  {
    Mutator mutator(rng_seed);
    for (std::size_t k = 0; k < n; ++k)
      {
        const std::string text = k == 0 ? seed : mutator.mutate(seed);
        if (k < first)
          continue;
        write_text(path, text);
        ::alarm(10); // a hang ends the child with SIGALRM
        const auto start   = Clock::now();
        int        outcome = other_error;
        try
          {
            bool built = false;
            parse(k, built);
            outcome = built ? parsed_built : parsed;
          }
        catch (const dem::Error &e)
          {
            outcome = std::strlen(e.what()) > 10 ? refused : no_explanation;
          }
        catch (const std::exception &e)
          {
            std::fprintf(stderr,
                         "mutation %zu: not a dem::Error but %s: %.1500s\n",
                         k,
                         typeid(e).name(),
                         e.what());
          }
        catch (...)
          {
            std::fprintf(stderr, "mutation %zu: an unknown exception\n", k);
          }
        const Record record{
          k,
          outcome,
          std::chrono::duration<double>(Clock::now() - start).count()};
        if (::write(out, &record, sizeof(record)) != sizeof(record))
          ::_exit(2);
      }
    std::fflush(stderr);
    ::_exit(0);
  }

  /**
   * Runs `parse` on `n` mutations of `seed` written to `path`, in a child
   * process: a crash or a hang (10 s) is one failed input among the others,
   * reported with the input (kept as `<path>.failure-<k>`), and a new child
   * goes on with the next one. The parent never runs the readers (no thread
   * pool is forked).
   */
  Tally
  fuzz(const std::string                              &name,
       const std::string                              &seed,
       const fs::path                                 &path,
       const std::size_t                               n,
       const std::uint64_t                             rng_seed,
       const std::function<void(std::size_t, bool &)> &parse)
  {
    Tally tally;
    auto  fail = [&](const std::size_t k, const std::string &what) {
      ++tally.failed;
      const std::string kept = path.string() + ".failure-" + std::to_string(k);
      std::error_code   error;
      fs::copy_file(path, kept, fs::copy_options::overwrite_existing, error);
      std::ifstream in(kept, std::ios::binary);
      std::string   head(600, '\0');
      in.read(head.data(), static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<std::size_t>(in.gcount()));
      ADD_FAILURE() << name << " mutation " << k << ": " << what
                    << "; the input is in " << kept
                    << "; its first 600 bytes:\n"
                    << head;
    };
    std::size_t next = 0;
    while (next < n)
      {
        int channel[2];
        if (::pipe(channel) != 0)
          {
            ADD_FAILURE() << "pipe failed: " << std::strerror(errno);
            return tally;
          }
        std::fflush(nullptr);
        const pid_t child = ::fork();
        if (child < 0)
          {
            ADD_FAILURE() << "fork failed: " << std::strerror(errno);
            return tally;
          }
        if (child == 0)
          {
            ::close(channel[0]);
            run_inputs(seed, path, next, n, rng_seed, parse, channel[1]);
          }
        ::close(channel[1]);
        Record record;
        while (true)
          {
            const ssize_t got = ::read(channel[0], &record, sizeof(record));
            if (got < 0 && errno == EINTR)
              continue;
            if (got != sizeof(record))
              break;
            next = record.k + 1;
            if (record.seconds > tally.slowest)
              {
                tally.slowest      = record.seconds;
                tally.slowest_case = record.k;
              }
            if (record.k == 0)
              {
                EXPECT_TRUE(record.outcome == parsed ||
                            record.outcome == parsed_built)
                  << name << ": the seed must parse";
              }
            if (record.outcome == parsed || record.outcome == parsed_built)
              {
                ++tally.parsed;
                tally.systems += record.outcome == parsed_built;
              }
            else if (record.outcome == refused)
              ++tally.refused;
            else
              fail(record.k,
                   record.outcome == no_explanation ?
                     "a dem::Error without a message" :
                     "another exception than dem::Error (message above)");
          }
        ::close(channel[0]);
        int status = 0;
        while (::waitpid(child, &status, 0) < 0 && errno == EINTR)
          continue;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
          break; // all done
        // The child died on input `next`.
        fail(next,
             WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM ?
               "a hang (over 10 s)" :
             WIFSIGNALED(status) ?
               "a crash (signal " + std::to_string(WTERMSIG(status)) + ")" :
               "the child exited with status " +
                 std::to_string(WEXITSTATUS(status)));
        ++next;
      }
    std::printf("%-18s %6zu inputs: %6zu parsed (%zu systems built), %6zu "
                "refused, %zu failed; slowest %.3f s (mutation %zu)\n",
                name.c_str(),
                n,
                tally.parsed,
                tally.systems,
                tally.refused,
                tally.failed,
                tally.slowest,
                tally.slowest_case);
    EXPECT_LT(tally.slowest, 2.0) << "mutation " << tally.slowest_case;
    EXPECT_GT(tally.parsed, 0u);
    EXPECT_GT(tally.refused, 0u);
    return tally;
  }

  struct FuzzDirectory
  {
    fs::path dir;

    FuzzDirectory()
    {
      dir = fs::temp_directory_path() /
            ("demfem_fuzz_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
      fs::remove_all(dir);
      fs::create_directories(dir);
    }

    ~FuzzDirectory()
    {
      if (!::testing::Test::HasFailure())
        fs::remove_all(dir);
    }
  };

  const std::string source = DEMFEM_SOURCE_DIR;
} // namespace


TEST(FuzzInput, SceneParameterFiles)
{
  FuzzDirectory     d;
  const std::string seed = read_text(source + "/cases/settling/settling.prm");
  const fs::path    path = d.dir / "scene.prm";
  fuzz("scene .prm", seed, path, 4000, 1, [&](std::size_t, bool &) {
    cases::read_scene_parameters(path.string(), (d.dir / "out").string());
  });
  EXPECT_FALSE(fs::exists(d.dir / "out")) << "a reader wrote output";
}


TEST(FuzzInput, TriaxialParameterFiles)
{
  FuzzDirectory     d;
  const std::string seed = read_text(source + "/cases/rigid-backbone.prm");
  const fs::path    path = d.dir / "triaxial.prm";
  fuzz("triaxial .prm", seed, path, 3000, 2, [&](std::size_t k, bool &) {
    cases::read_triaxial_parameters(path.string(), k % 2 == 1, "");
  });
}


TEST(FuzzInput, ParticleFiles)
{
  FuzzDirectory d;
  // The materials, walls and numerics of the settling scene.
  const cases::SceneParameters scene =
    cases::read_scene_parameters(source + "/cases/settling/settling.prm",
                                 (d.dir / "out").string());
  std::vector<dem::Material> materials = scene.materials;
  materials.push_back(materials.front()); // material 1 for the ellipses
  const fs::path path = d.dir / "particles.csv";

  auto parse_and_build = [&](std::size_t, bool &built) {
    dem::ParticleStore particles =
      cases::read_particle_file(path.string(), materials);
    // The System's own checks (initial overlap, time step) on what parsed;
    // cheap for these small files.
    cases::make_system(std::move(particles),
                       materials,
                       scene.walls,
                       scene.system,
                       path.string(),
                       scene.initial_overlap_tolerance);
    built = true;
  };

  // The settling packing (its first 120 disks) and a small mixed one.
  const std::vector<std::string> lines =
    split_lines(read_text(source + "/cases/settling/particles.csv"));
  const std::string disks =
    join_lines(std::vector<std::string>(lines.begin(), lines.begin() + 121));
  fuzz("particles (disks)", disks, path, 2000, 3, parse_and_build);

  const std::string mixed =
    std::string(cases::particle_file_header) +
    "\n"
    "disk,0.004,0.004,0,0,0,0,0.002,,,0\n"
    "ellipse,0.012,0.004,0.3,0.1,-0.2,5,,0.003,0.0015,1\n"
    "ellipse,0.020,0.004,1.2,0,0,0,,0.0025,0.0025,1\n"
    "disk,0.028,0.004,0,0,-1,0,0.0019,,,0\n"
    "ellipse,0.008,0.012,-0.7,0,0,-3,,0.003,0.001,0\n"
    "disk,0.016,0.012,0,0,0,0,0.002,,,1\n";
  fuzz("particles (mixed)", mixed, path, 1500, 4, parse_and_build);
}
