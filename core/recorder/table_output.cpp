#include "recorder/table_output.hpp"

#include "io/csv_writer.hpp"
#include "io/npy.hpp"
#include "recorder/anti_alias.hpp"

namespace trackdyn::recorder {

const char* extension(FileFormat format) { return format == FileFormat::npy ? ".npy" : ".csv"; }

std::unique_ptr<io::TableWriter> open_table(const std::filesystem::path& dir, const std::string& stem,
                                            const std::vector<std::string>& columns,
                                            const TableOutput& output) {
  const std::filesystem::path file = dir / (stem + extension(output.format));
  std::unique_ptr<io::TableWriter> writer;
  if (output.format == FileFormat::npy)
    writer = std::make_unique<io::NpyWriter>(file, columns);
  else
    writer = std::make_unique<io::CsvWriter>(file, columns);
  if (output.decimation > 1)
    writer = std::make_unique<DecimatingWriter>(std::move(writer), columns.size(), output.decimation);
  return writer;
}

}  // namespace trackdyn::recorder
