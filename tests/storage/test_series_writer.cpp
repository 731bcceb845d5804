#include <hdf5.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "storage/h5file.h"
#include "storage/series_writer.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

double value(std::uint64_t sample, std::size_t column) {
  return std::sin(1e-3 * static_cast<double>(sample) + static_cast<double>(column)) * (1.0 + static_cast<double>(column)) +
         static_cast<double>(sample) * 1e-7;
}

// Writes n samples of the signals, reads them back, and checks every value bit for bit.
void write_and_check(const std::string& path, const std::vector<SignalSpec>& specs, std::uint64_t n,
                     std::size_t block) {
  {
    H5File f = H5File::create(path, true);
    SeriesWriter w(f, "/timeseries", specs, block);
    std::vector<double> row(w.row_width());
    for (std::uint64_t s = 0; s < n; ++s) {
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = value(s, c);
      w.append(row.data());
    }
    REQUIRE(w.samples() == n);
    w.finish();
    REQUIRE_THROWS_AS(w.append(row.data()), StorageError);
  }
  H5File f = H5File::open_ro(path);
  std::size_t offset = 0;
  for (const auto& s : specs) {
    const auto a = f.read_array_double("/timeseries/" + s.name);
    if (s.width == 1)
      REQUIRE(a.dims == Dims{n});
    else
      REQUIRE(a.dims == Dims{n, s.width});
    std::size_t bad = 0;
    for (std::uint64_t r = 0; r < n; ++r)
      for (std::size_t k = 0; k < s.width; ++k)
        if (!same_bits(a.data[r * s.width + k], value(r, offset + k))) ++bad;
    INFO("signal " << s.name);
    REQUIRE(bad == 0);
    const auto m = f.read_meta("/timeseries/" + s.name);
    REQUIRE(m.unit == s.meta.unit);
    REQUIRE(m.frame == s.meta.frame);
    offset += s.width;
  }
}

std::vector<SignalSpec> trace_like_signals() {
  return {{"t", 1, {"s", "time", "", ""}},
          {"p", 3, {"m", "UAV CoM position", "W", "x,y,z"}},
          {"quat", 4, {"1", "R_WB as a unit quaternion", "", "w,x,y,z"}},
          {"alpha", 2, {"rad", "arm joints", "", ""}},
          {"J_v_hat", 6, {"kg m^2", "inertia estimate", "B", "Jxx,Jyy,Jzz,Jxy,Jyz,Jzx"}},
          {"pos_err", 1, {"m", "position error norm", "", ""}}};
}

}  // namespace

TEST_CASE("SeriesWriter returns 10123 samples of several widths exactly when n is not a multiple of the block",
          "[storage][series]") {
  write_and_check(temp_file("series_10123"), trace_like_signals(), 10123, 4096);
}

TEST_CASE("SeriesWriter is exact for small blocks and for sample counts of one block and of zero",
          "[storage][series]") {
  write_and_check(temp_file("series_small_block"), trace_like_signals(), 1000, 61);
  write_and_check(temp_file("series_one_block"), trace_like_signals(), 4096, 4096);
  write_and_check(temp_file("series_empty"), trace_like_signals(), 0, 4096);
}

TEST_CASE("SeriesWriter datasets are chunked by the block and compressed", "[storage][series]") {
  const std::string path = temp_file("series_layout");
  {
    H5File f = H5File::create(path, false);
    SeriesWriter w(f, "/timeseries", trace_like_signals(), 512);
    std::vector<double> row(w.row_width(), 0.0);
    for (int i = 0; i < 5000; ++i) {
      row[0] = 1e-3 * i;
      w.append(row.data());
    }
    REQUIRE(w.offset("p") == 1);
    REQUIRE(w.offset("quat") == 4);
    REQUIRE(w.offset(std::size_t{5}) == 16);
  }  // the destructor finishes
  H5File f = H5File::open_ro(path);
  REQUIRE(f.dims("/timeseries/p") == Dims{5000, 3});
  REQUIRE(f.list("/timeseries") == std::vector<std::string>{"t", "p", "quat", "alpha", "J_v_hat", "pos_err"});
  const hid_t d = H5Dopen2(f.native_id(), "/timeseries/p", H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  hsize_t chunk[2] = {0, 0};
  REQUIRE(H5Pget_chunk(dcpl, 2, chunk) == 2);
  REQUIRE(chunk[0] == 512);
  REQUIRE(chunk[1] == 3);
  REQUIRE(H5Pget_nfilters(dcpl) == 2);  // shuffle + deflate
  H5Pclose(dcpl);
  H5Dclose(d);
  // A mostly constant trace compresses well below its raw size.
  REQUIRE(std::filesystem::file_size(path) < 5000 * 17 * 8 / 4);
}

TEST_CASE("SeriesWriter refuses zero widths and duplicate names", "[storage][series]") {
  H5File f = H5File::create(temp_file("series_bad"), false);
  REQUIRE_THROWS_AS(SeriesWriter(f, "/a", {{"x", 0, {}}}), StorageError);
  REQUIRE_THROWS_AS(SeriesWriter(f, "/b", {{"x", 1, {}}, {"x", 2, {}}}), StorageError);
  REQUIRE_THROWS_AS(SeriesWriter(f, "/c", {}), StorageError);
}

// Not run by ctest (hidden): `test_storage "[.timing]"` prints the cost per sample, split into
// the append itself (block larger than the run: no write until finish) and the amortized
// cost with the default block, which includes shuffle + deflate(4) and the HDF5 writes.
// The rows are smooth non-repeating signals with full-entropy mantissas, like a simulation's.
TEST_CASE("SeriesWriter append cost per sample", "[.timing]") {
  std::vector<SignalSpec> specs;
  const std::size_t widths[] = {1, 3, 3, 3, 4, 3, 2, 2, 2, 3, 3, 1, 1, 1, 1, 3, 2, 1, 3, 6, 3, 3, 3, 3, 3, 1, 3, 1, 3, 3, 1, 1, 1};
  for (std::size_t i = 0; i < std::size(widths); ++i) specs.push_back({std::string("s").append(std::to_string(i)), widths[i], {}});
  const int n = 200'000;
  using clock = std::chrono::steady_clock;
  auto ns = [&](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::nano>(b - a).count() / n; };
  // Each column a slowly rotating phasor (sin of a different frequency), advanced per sample.
  std::vector<double> re(77), im(77), cr(77), ci(77);
  for (std::size_t c = 0; c < 77; ++c) {
    re[c] = 1.0;
    im[c] = 0.0;
    const double w = 1e-4 * static_cast<double>(c + 1);
    cr[c] = std::cos(w);
    ci[c] = std::sin(w);
  }
  auto next = [&](std::vector<double>& row) {
    for (std::size_t c = 0; c < 77; ++c) {
      const double r = re[c] * cr[c] - im[c] * ci[c];
      im[c] = re[c] * ci[c] + im[c] * cr[c];
      re[c] = r;
      row[c] = im[c] * static_cast<double>(c + 1);
    }
  };
  std::vector<double> row(77);
  const auto b0 = clock::now();
  for (int s = 0; s < n; ++s) next(row);
  const auto b1 = clock::now();
  std::printf("making a row: %.1f ns/sample (subtract from the append loops)\n", ns(b0, b1));
  {
    // Default block: time the appends that only copy into the buffer separately from the
    // appends that complete a block (de-interleave, shuffle, deflate, HDF5 write).
    const std::string path = temp_file("series_timing");
    H5File f = H5File::create(path, true);
    const std::size_t block = 4096;
    SeriesWriter w(f, "/timeseries", specs, block);
    REQUIRE(w.row_width() == 77);
    double copy_ns = 0, block_ns = 0, make_ns = 0;
    int copies = 0, blocks = 0;
    auto t = clock::now();
    for (int s = 0; s < n; ++s) {
      const bool completes = (static_cast<std::size_t>(s) + 1) % block == 0;
      if (completes) {
        const auto a = clock::now();
        copy_ns += std::chrono::duration<double, std::nano>(a - t).count();
        next(row);
        const auto b = clock::now();
        w.append(row.data());
        t = clock::now();
        block_ns += std::chrono::duration<double, std::nano>(t - b).count();
        make_ns += std::chrono::duration<double, std::nano>(b - a).count();
        ++blocks;
      } else {
        next(row);
        w.append(row.data());
        ++copies;
      }
    }
    const auto a = clock::now();
    copy_ns += std::chrono::duration<double, std::nano>(a - t).count();
    w.finish();
    const auto b = clock::now();
    const double make = ns(b0, b1);
    std::printf("block %zu, row of %zu doubles: buffering append %.1f ns/sample (row making subtracted), "
                "block write %.2f ms per block = %.1f ns/sample amortized, finish %.2f ms; "
                "file %.1f MB for %.1f MB raw\n",
                block, w.row_width(), copy_ns / copies - make, block_ns / blocks / 1e6, block_ns / blocks / block,
                std::chrono::duration<double, std::milli>(b - a).count(),
                static_cast<double>(std::filesystem::file_size(path)) / 1e6, n * 77 * 8 / 1e6);
    (void)make_ns;
  }
  SUCCEED();
}
