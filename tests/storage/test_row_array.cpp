#include <hdf5.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "storage/h5file.h"
#include "storage/row_array.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

std::vector<double> row_values(std::uint64_t i, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = std::sin(static_cast<double>(i * 1000 + k)) * 10.0;
  return v;
}

void check_rows(const RowArray& a, const std::vector<std::uint64_t>& written) {
  for (std::uint64_t i = 0; i < a.n_rows(); ++i) {
    const auto r = a.read_row(i);
    REQUIRE(r.size() == a.row_size());
    const bool w = std::find(written.begin(), written.end(), i) != written.end();
    const auto e = row_values(i, r.size());
    for (std::size_t k = 0; k < r.size(); ++k) {
      INFO("row " << i << " element " << k);
      if (w)
        REQUIRE(same_bits(r[k], e[k]));
      else
        REQUIRE(std::isnan(r[k]));
    }
  }
}

}  // namespace

TEST_CASE("RowArray rows written in any order read back exactly and unwritten rows are NaN", "[storage][rows]") {
  const std::string path = temp_file("row_array");
  const std::vector<std::uint64_t> written = {7, 0, 3, 9};
  for (const bool compress : {false, true}) {
    {
      H5File f = H5File::create(path, true);
      RowArray a = RowArray::create(f, "/timeseries/p", 10, {200, 3}, {"m", "position", "W", "x,y,z"}, compress);
      RowArray b = RowArray::create(f, "timeseries/psi", 10, {200}, {"rad", "yaw"}, compress);
      REQUIRE(a.row_size() == 600);
      REQUIRE(a.row_shape() == Dims{200, 3});
      for (auto i : written) {
        a.write_row(i, row_values(i, 600).data());
        b.write_row(i, row_values(i, 200).data());
      }
      REQUIRE_THROWS_AS(a.write_row(10, row_values(10, 600).data()), StorageError);
      check_rows(a, written);
    }
    H5File f = H5File::open_ro(path);
    REQUIRE(f.dims("/timeseries/p") == Dims{10, 200, 3});
    REQUIRE(f.read_meta("/timeseries/p").frame == "W");
    RowArray a = RowArray::open(f, "/timeseries/p"), b = RowArray::open(f, "/timeseries/psi");
    check_rows(a, written);
    check_rows(b, written);
    REQUIRE_THROWS_AS(a.write_row(1, row_values(1, 600).data()), StorageError);  // read-only
    const hid_t d = H5Dopen2(f.native_id(), "/timeseries/p", H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(d);
    H5D_alloc_time_t alloc;
    H5Pget_alloc_time(dcpl, &alloc);
    REQUIRE(H5Pget_nfilters(dcpl) == (compress ? 2 : 0));
    // Crash-safe default: storage allocated at creation, so row writes change no metadata.
    if (!compress) REQUIRE(alloc == H5D_ALLOC_TIME_EARLY);
    H5Pclose(dcpl);
    H5Dclose(d);
  }
}
