// `twin convert IN OUT`: point formats into one another, cropping while reading.
#include <cstdio>
#include <memory>

#include "twin/app/crop_option.h"
#include "twin/app/internal/command.h"
#include "twin/app/progress.h"
#include "twin/core/atomic_file.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {

struct ConvertOptions {
  std::string input, output;
  std::vector<double> crop_box, crop_sphere;
  bool ascii = false;
  bool big_endian = false;
  bool compressed = false;
  bool double_coordinates = false;
  bool reject_non_finite = false;
};

int runConvert(const ConvertOptions& o, const GlobalOptions& global) {
  checkOutputIsNotInput(o.output, {o.input});
  PointReadOptions read;
  read.crop = cropFromOptions(o.crop_box, o.crop_sphere);
  read.reject_non_finite = o.reject_non_finite;
  // Checking the output format before reading saves a long read that could not be written.
  PointWriteOptions write;
  write.format = pointFormatFromExtension(o.output);
  write.binary = !o.ascii;
  write.big_endian = o.big_endian;
  write.compressed = o.compressed;
  write.double_coordinates = o.double_coordinates;

  PointReadStats stats;
  PointCloud cloud;
  {
    ProgressBar bar("reading " + o.input, !global.quiet);
    cloud = readPointCloud(o.input, read, &stats,
                           [&](std::uint64_t done, std::uint64_t total) { bar.update(done, total); });
  }
  writePointCloud(o.output, cloud, write);
  if (!global.quiet) {
    std::printf("%s -> %s: %zu points written (%llu in file, %llu non-finite dropped, %llu cropped out, "
                "%llu missing cells), %zu scans\n",
                o.input.c_str(), o.output.c_str(), cloud.size(),
                static_cast<unsigned long long>(stats.points_in_file),
                static_cast<unsigned long long>(stats.non_finite_dropped),
                static_cast<unsigned long long>(stats.cropped_out),
                static_cast<unsigned long long>(stats.missing_cells), cloud.scans.size());
  }
  return 0;
}

}  // namespace

CommandSpec convertCommand() {
  return {"convert", "Convert a point file to another format (PTX, PLY, PCD, XYZ/TXT)",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<ConvertOptions>();
            sub.add_option("input", o->input, "Input point file")->required();
            sub.add_option("output", o->output, "Output point file (format from the extension)")->required();
            sub.add_option("--crop-box", o->crop_box, "min_x,min_y,min_z,max_x,max_y,max_z (m)")->delimiter(',');
            sub.add_option("--crop-sphere", o->crop_sphere, "x,y,z,radius (m)")->delimiter(',');
            sub.add_flag("--ascii", o->ascii, "Text PLY/PCD instead of binary");
            sub.add_flag("--big-endian", o->big_endian, "Binary PLY in big-endian byte order");
            sub.add_flag("--compressed", o->compressed, "PCD binary_compressed (LZF)");
            sub.add_flag("--double", o->double_coordinates, "x/y/z as 64-bit floats (PLY/PCD)");
            sub.add_flag("--reject-non-finite", o->reject_non_finite,
                         "Fail on the first NaN/Inf coordinate instead of dropping and counting them");
            return [o, &global] { return runConvert(*o, global); };
          }};
}

}  // namespace twin::app
