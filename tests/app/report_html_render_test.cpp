// report.html of `twin check` opened in headless Chromium (Debian's chromium): a screenshot and the
// DOM after rendering. The page must render: the screenshot is a PNG of the window size (from its
// IHDR) that is not one blank colour (a blank page compresses to a few kB), and the rendered DOM
// holds the clearance plots with their points, the event table with rows, the scene picture and
// the verdict. Chromium missing is a failure, not a skip (the release check relies on this test).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <fstream>
#include <algorithm>
#include <string>

#include "check_test_twin.h"
#include "test_paths.h"

namespace twin {
namespace {
namespace fs = std::filesystem;
using test::readFileBytes;

const fs::path kChromium = "/usr/bin/chromium";

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::uint32_t bigEndian32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// Chromium with its profile, cache and HOME in the scratch folder (never ~).
std::string chromium(const fs::path& scratch, const std::string& args) {
  const fs::path home = scratch / "home", profile = scratch / "profile";
  fs::create_directories(home);
  fs::create_directories(profile);
  return "HOME=" + home.string() + " XDG_CONFIG_HOME=" + (home / ".config").string() + " XDG_CACHE_HOME=" +
         (home / ".cache").string() + " " + kChromium.string() +
         " --headless=new --no-sandbox --disable-gpu --no-first-run --disable-extensions --user-data-dir=" +
         profile.string() + " --window-size=1000,800 " + args;
}

TEST(ReportHtmlRender, ChromiumRendersPlotsTableSceneAndVerdict) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing (Debian package chromium)";
  const fs::path root = test::scratchDir();
  const fs::path twin = test::writeCheckTwin(root / "twin"), out = root / "out";
  ASSERT_EQ(shell(test::twinBinary().string() + " -q check " + twin.string() + " --program weld_fixture --tolerance 0.02 --out " +
                  out.string() + " > /dev/null 2> " + (root / "check_err.txt").string()),
            0)
      << readFileBytes(root / "check_err.txt");
  const fs::path html = fs::absolute(out / "report.html");
  ASSERT_TRUE(fs::exists(html));
  const std::string url = "file://" + html.string();

  const fs::path png = root / "report.png";
  ASSERT_EQ(shell(chromium(root, "--screenshot=" + png.string() + " " + url) + " > " + (root / "shot_log.txt").string() +
                  " 2>&1"),
            0)
      << readFileBytes(root / "shot_log.txt");
  ASSERT_TRUE(fs::exists(png)) << readFileBytes(root / "shot_log.txt");
  const std::string image = readFileBytes(png);
  // PNG signature, then the IHDR chunk: width and height big-endian at bytes 16 and 20.
  ASSERT_GE(image.size(), 33u);
  EXPECT_EQ(image.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(image.substr(12, 4), "IHDR");
  EXPECT_EQ(bigEndian32(image, 16), 1000u);
  EXPECT_EQ(bigEndian32(image, 20), 800u);
  // A single-colour 1000 x 800 PNG deflates to about 4 kB; text, plots and the scene make far more.
  EXPECT_GT(image.size(), 20'000u);

  const fs::path dom = root / "dom.html";
  ASSERT_EQ(shell(chromium(root, "--dump-dom " + url) + " > " + dom.string() + " 2> " + (root / "dom_log.txt").string()), 0)
      << readFileBytes(root / "dom_log.txt");
  const std::string d = readFileBytes(dom);
  // The clearance timelines: polylines with at least a few points each.
  // (found by hand: std::regex recurses per character and overflows the stack on long attributes)
  std::size_t plots = 0;
  for (std::size_t at = d.find("<polyline class=\"clearance\""); at != std::string::npos;
       at = d.find("<polyline class=\"clearance\"", at + 1)) {
    const std::size_t end = d.find('>', at);
    const std::size_t points = d.find("points=\"", at);
    ASSERT_TRUE(points != std::string::npos && points < end) << d.substr(at, 300);
    const std::string list = d.substr(points + 8, d.find('"', points + 8) - points - 8);
    EXPECT_GE(std::count(list.begin(), list.end(), ','), 3) << list.substr(0, 200);
    ++plots;
  }
  EXPECT_GE(plots, 1u) << d.substr(0, 2000);
  // The event table: a header row and one row per event (the program has events).
  const std::size_t table = d.find("<table id=\"events\">");
  ASSERT_NE(table, std::string::npos);
  const std::string events = d.substr(table, d.find("</table>", table) - table);
  std::size_t rows = 0;
  for (std::size_t at = events.find("<tr"); at != std::string::npos; at = events.find("<tr", at + 1)) ++rows;
  EXPECT_GE(rows, 2u) << events.substr(0, 1000);
  EXPECT_EQ(events.find("no events"), std::string::npos);
  EXPECT_NE(d.find("<svg class=\"scene\""), std::string::npos);
  EXPECT_NE(d.find("<polygon"), std::string::npos);  // the posed meshes in the scene picture
  EXPECT_NE(d.find("id=\"verdict\""), std::string::npos);
  EXPECT_NE(d.find(">FAIL<"), std::string::npos);
}

}  // namespace
}  // namespace twin
