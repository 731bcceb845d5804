#include <hdf5.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "common/version.h"
#include "storage/file_header.h"
#include "storage/h5file.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

const std::string kYaml =
    "# scenario ψ, ‖p − p_d‖ in m\n"
    "vehicle:\n"
    "  mass: 1.5        # kg\n"
    "  inertia: [0.02, 0.02, 0.04]\n"
    "name: \"Überflug 🚁\"\n"
    "notes: |\n"
    "  line one\n"
    "\n"
    "  line three, after an empty line\t(tab)\n";

template <class T>
std::vector<T> pattern(std::size_t n) {
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_floating_point_v<T>)
      v[i] = std::sin(0.37 * static_cast<double>(i)) * 1e3 + 1e-9 * static_cast<double>(i);
    else
      v[i] = static_cast<T>((i * 2654435761u) % 251) - 125;  // mixed signs, fits int8
  }
  return v;
}

template <class T>
void round_trip_shape(H5File& f, const std::string& path, const Dims& dims) {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  const auto data = pattern<T>(n);
  f.write_array(path, data.data(), dims, DatasetMeta{"m", "test " + path, "W", "x,y,z"});
  const Array<T> back = f.read_array<T>(path);
  REQUIRE(back.dims == dims);
  REQUIRE(back.data == data);
  REQUIRE(f.dims(path) == dims);
}

int n_filters(const H5File& f, const std::string& path, H5D_layout_t* layout) {
  const hid_t d = H5Dopen2(f.native_id(), path.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  *layout = H5Pget_layout(dcpl);
  const int n = H5Pget_nfilters(dcpl);
  H5Pclose(dcpl);
  H5Dclose(d);
  return n;
}

}  // namespace

TEST_CASE("UTF-8 strings including multi-line YAML round-trip exactly through datasets and attributes",
          "[storage]") {
  const std::string path = temp_file("strings");
  {
    H5File f = H5File::create(path, false);
    f.write_string("/scenario", kYaml, {"1", "the resolved scenario"});
    f.write_string("/empty", "");
    f.write_string("/deep/nested/text", "ψ_d");
    f.set_attr("/", "command_line", "uamc sim 'a b.yaml' --out=ü.h5");
    f.set_attr("/scenario", "note", kYaml);
    f.set_attr("/", "names", std::vector<std::string>{"success", "", "ψ", "a,b;c"});
    f.set_attr("/", "no_names", std::vector<std::string>{});
    f.close();
  }
  H5File f = H5File::open_ro(path);
  REQUIRE(f.read_string("/scenario") == kYaml);
  REQUIRE(f.read_string("/empty").empty());
  REQUIRE(f.read_string("deep/nested/text") == "ψ_d");
  REQUIRE(f.get_attr_string("/", "command_line") == "uamc sim 'a b.yaml' --out=ü.h5");
  REQUIRE(f.get_attr_string("/scenario", "note") == kYaml);
  REQUIRE(f.get_attr_strings("/", "names") == std::vector<std::string>{"success", "", "ψ", "a,b;c"});
  REQUIRE(f.get_attr_strings("/", "no_names").empty());
  const DatasetMeta m = f.read_meta("/scenario");
  REQUIRE(m.unit == "1");
  REQUIRE(m.description == "the resolved scenario");
  REQUIRE(m.frame.empty());
  REQUIRE(f.is_group("/deep/nested"));
  REQUIRE(f.is_dataset("/deep/nested/text"));
}

TEST_CASE("Numeric attributes keep their type and value and set_attr replaces an existing one", "[storage]") {
  const std::string path = temp_file("attrs");
  H5File f = H5File::create(path, false);
  f.create_group("/metrics");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.set_attr("/metrics", "rms_pos_err", 0.125);
  f.set_attr("/metrics", "nan_metric", nan);
  f.set_attr("/", "seed", std::int64_t{-9007199254740993});
  f.set_attr("/metrics", "outcome", std::int32_t{3});
  f.set_attr("/", "complete", std::int8_t{1});
  f.set_attr("/", "ci", std::vector<double>{-0.5, 1e-300, 2.5});
  f.set_attr("/", "ids", std::vector<std::int64_t>{1, -2, 3});
  f.set_attr("/", "replaced", "first");
  f.set_attr("/", "replaced", 2.0);
  f.close();

  H5File r = H5File::open_ro(path);
  REQUIRE(r.get_attr_double("/metrics", "rms_pos_err") == 0.125);
  REQUIRE(std::isnan(r.get_attr_double("/metrics", "nan_metric")));
  REQUIRE(r.get_attr_int64("/", "seed") == -9007199254740993);
  REQUIRE(r.get_attr_int64("/metrics", "outcome") == 3);
  REQUIRE(r.get_attr_int64("/", "complete") == 1);
  REQUIRE(r.get_attr_doubles("/", "ci") == std::vector<double>{-0.5, 1e-300, 2.5});
  REQUIRE(r.get_attr_int64s("/", "ids") == std::vector<std::int64_t>{1, -2, 3});
  REQUIRE(r.get_attr_double("/", "replaced") == 2.0);
  REQUIRE(r.has_attr("/", "seed"));
  REQUIRE_FALSE(r.has_attr("/", "nope"));
  REQUIRE_THROWS_AS(r.get_attr_string("/", "seed"), StorageError);
  REQUIRE_THROWS_AS(r.get_attr_int64("/metrics", "rms_pos_err"), StorageError);
  REQUIRE_THROWS_AS(r.get_attr_double("/", "ci"), StorageError);  // three values, not one

  // The stored widths are those of the argument types (docs/FORMAT.md: complete is int8).
  const hid_t a = H5Aopen(r.native_id(), "complete", H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  REQUIRE(H5Tget_size(t) == 1);
  H5Tclose(t);
  H5Aclose(a);
}

TEST_CASE("Arrays of every element type and shape round-trip exactly", "[storage]") {
  const std::string path = temp_file("arrays");
  H5File f = H5File::create(path, false);
  const std::vector<Dims> shapes = {{}, {0}, {1}, {7}, {3, 4}, {2, 3, 4}, {0, 3}, {5000, 3}, {6, 700, 3}};
  int k = 0;
  for (const auto& dims : shapes) {
    const std::string s = std::to_string(k++);
    round_trip_shape<double>(f, "/f64/" + s, dims);
    round_trip_shape<std::int64_t>(f, "/i64/" + s, dims);
    round_trip_shape<std::int32_t>(f, "/i32/" + s, dims);
    round_trip_shape<std::int8_t>(f, "/i8/" + s, dims);
  }
  // Special doubles keep their bits.
  const std::vector<double> special = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::max()};
  f.write_array("/special", special);
  const auto back = f.read_array_double("/special");
  REQUIRE(back.data.size() == special.size());
  for (std::size_t i = 0; i < special.size(); ++i) REQUIRE(same_bits(back.data[i], special[i]));
  f.close();

  H5File r = H5File::open_ro(path);
  REQUIRE(r.read_array_int8("/i8/3").data == pattern<std::int8_t>(7));  // after reopening
  // Small arrays are contiguous, large ones chunked with shuffle + deflate.
  H5D_layout_t layout;
  REQUIRE(n_filters(r, "/f64/3", &layout) == 0);
  REQUIRE(layout == H5D_CONTIGUOUS);
  REQUIRE(n_filters(r, "/f64/7", &layout) == 2);
  REQUIRE(layout == H5D_CHUNKED);
  REQUIRE(n_filters(r, "/i8/8", &layout) == 2);
  // Integers read as double; doubles refuse an integer read.
  const auto as_double = r.read_array_double("/i32/4");
  const auto ints = pattern<std::int32_t>(12);
  for (std::size_t i = 0; i < ints.size(); ++i) REQUIRE(as_double.data[i] == static_cast<double>(ints[i]));
  REQUIRE_THROWS_AS(r.read_array_int64("/f64/4"), StorageError);
  REQUIRE(r.read_meta("/f64/5").frame == "W");
  REQUIRE(r.read_meta("/f64/5").components == "x,y,z");
  REQUIRE(r.read_meta("/f64/5").unit == "m");
}

TEST_CASE("Create refuses an existing file unless told to overwrite it", "[storage]") {
  const std::string path = temp_file("exists");
  {
    H5File f = H5File::create(path, false);
    f.write_string("/old", "old content");
  }
  try {
    H5File::create(path, false);
    FAIL("create did not refuse an existing file");
  } catch (const StorageError& e) {
    REQUIRE(e.file() == path);
    REQUIRE(std::string(e.what()).find(path) != std::string::npos);
  }
  {
    H5File f = H5File::open_ro(path);
    REQUIRE(f.read_string("/old") == "old content");  // untouched by the refused create
  }
  H5File f = H5File::create(path, true);
  REQUIRE_FALSE(f.has("/old"));
}

TEST_CASE("HDF5 failures become StorageError naming the file and object", "[storage]") {
  const std::string path = temp_file("errors");
  REQUIRE_THROWS_AS(H5File::open_ro(path), StorageError);
  REQUIRE_THROWS_AS(H5File::open_rw(path), StorageError);
  {
    H5File f = H5File::create(path, false);
    f.write_string("/text", "x");
    REQUIRE_THROWS_AS(f.write_string("/text", "again"), StorageError);  // no silent replace
    try {
      (void)f.read_string("/missing/dataset");
      FAIL("no exception");
    } catch (const StorageError& e) {
      REQUIRE(e.object() == "/missing/dataset");
      REQUIRE(std::string(e.what()).find("/missing/dataset") != std::string::npos);
    }
    REQUIRE_THROWS_AS(f.write_array("/text/under_a_dataset", std::vector<double>{1.0}), StorageError);
    REQUIRE_THROWS_AS(f.write_string("a//b", "x"), StorageError);
  }
  H5File r = H5File::open_ro(path);
  try {
    r.set_attr("/", "x", 1.0);
    FAIL("wrote to a read-only file");
  } catch (const StorageError& e) {
    REQUIRE(e.file() == path);
  }
}

TEST_CASE("Group listing follows creation order and remove unlinks", "[storage]") {
  const std::string path = temp_file("listing");
  H5File f = H5File::create(path, false);
  const std::vector<std::string> names = {"zeta", "alpha", "vehicle.mass", "disturbance.force_w[0]", "beta",
                                          "m1", "m2", "m3", "m4", "m5", "m6"};  // > 8: dense group storage too
  for (const auto& n : names) f.write_array("/g/" + n, std::vector<double>{1.0});
  REQUIRE(f.list("/g") == names);
  REQUIRE(f.list("/") == std::vector<std::string>{"g"});
  f.remove("/g/alpha");
  REQUIRE_FALSE(f.has("/g/alpha"));
  REQUIRE(f.list("/g").size() == names.size() - 1);
  REQUIRE(f.has("/g/zeta"));
  REQUIRE_FALSE(f.has("/nothing/here"));
}

TEST_CASE("copy_object copies a group with datasets and attributes into another file", "[storage]") {
  const std::string a = temp_file("copy_src"), b = temp_file("copy_dst");
  H5File src = H5File::create(a, false);
  src.write_array("/trials/metrics/m", pattern<double>(10000), {"m", "metric"});
  src.write_array("/trials/index", std::vector<std::int64_t>{0, 1, 2});
  src.set_attr("/trials", "note", "shard 0");
  H5File dst = H5File::create(b, false);
  copy_object(src, "/trials", dst, "/shards/0/trials");
  REQUIRE_THROWS_AS(copy_object(src, "/trials", dst, "/shards/0/trials"), StorageError);
  REQUIRE_THROWS_AS(copy_object(src, "/nothing", dst, "/x"), StorageError);
  dst.close();
  H5File r = H5File::open_ro(b);
  REQUIRE(r.read_array_double("/shards/0/trials/metrics/m").data == pattern<double>(10000));
  REQUIRE(r.read_array_int64("/shards/0/trials/index").data == std::vector<std::int64_t>{0, 1, 2});
  REQUIRE(r.get_attr_string("/shards/0/trials", "note") == "shard 0");
  REQUIRE(r.read_meta("/shards/0/trials/metrics/m").unit == "m");
}

TEST_CASE("The root header attributes round-trip and h5dump reads the file", "[storage]") {
  const std::string path = temp_file("header");
  {
    H5File f = H5File::create(path, false);
    FileHeader h = FileHeader::for_this_build("uamc-trace", "uamc sim x.yaml");
    write_header(f, h);
    f.write_array("/timeseries/t", std::vector<double>{0.0, 0.1}, {"s", "time"});
  }
  H5File f = H5File::open_ro(path);
  const FileHeader h = read_header(f);
  REQUIRE(h.format == "uamc-trace");
  REQUIRE(h.format_version == 1);
  REQUIRE(h.uamc_version == uamc::kVersion);
  REQUIRE(h.git_revision == uamc::kGitRevision);
  REQUIRE(h.created_utc.size() == 20);
  REQUIRE(h.created_utc.back() == 'Z');
  REQUIRE(h.command_line == "uamc sim x.yaml");
  std::string out;
  REQUIRE(uamc::storage::test::h5dump_header(path, out) == 0);
#ifdef UAMC_H5DUMP
  REQUIRE(out.find("ATTRIBUTE \"format\"") != std::string::npos);
  REQUIRE(out.find("DATASET \"t\"") != std::string::npos);
  REQUIRE(out.find("H5T_CSET_UTF8") != std::string::npos);
#endif
}

namespace {
// Creates much metadata: groups with attributes.
void make_metadata(hid_t file, int n) {
  const hid_t space = H5Screate(H5S_SCALAR);
  for (int g = 0; g < n; ++g) {
    const std::string p = std::string("/g").append(std::to_string(g));
    const hid_t grp = H5Gcreate2(file, p.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int a = 0; a < 4; ++a) {
      const double v = g + a;
      const hid_t at = H5Acreate2(grp, std::string("value").append(std::to_string(a)).c_str(), H5T_IEEE_F64LE, space,
                                  H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(at, H5T_NATIVE_DOUBLE, &v);
      H5Aclose(at);
    }
    H5Gclose(grp);
  }
  H5Sclose(space);
}
}  // namespace

TEST_CASE("Writable files write no metadata to disk between flushes", "[storage]") {
  // The metadata cache of writable files never evicts (h5file.cpp): creating more metadata
  // than the default cache holds leaves the file bytes as the last flush wrote them, until
  // the next flush. The same work on a file with the library's default cache does write.
  constexpr int kGroups = 6000;
  const std::string path = temp_file("no_eviction");
  {
    H5File f = H5File::create(path, false);
    H5AC_cache_config_t cfg;
    cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    REQUIRE(H5Fget_mdc_config(f.native_id(), &cfg) >= 0);
    REQUIRE_FALSE(cfg.evictions_enabled);
    f.write_string("/first", "x");
    f.flush();
    const auto before = uamc::storage::test::file_bytes(path);
    make_metadata(f.native_id(), kGroups);
    REQUIRE(uamc::storage::test::file_bytes(path) == before);
    f.flush();
    REQUIRE(uamc::storage::test::file_bytes(path).size() > before.size() + (1u << 20));
  }
  H5File r = H5File::open_ro(path);
  REQUIRE(r.get_attr_double("/g5999", "value3") == 5999.0 + 3);

  // Control: the library's default cache evicts (and so writes) before any flush.
  const std::string control = temp_file("default_cache");
  const hid_t fid = H5Fcreate(control.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(fid >= 0);
  H5Fflush(fid, H5F_SCOPE_LOCAL);
  const auto before = uamc::storage::test::file_bytes(control);
  make_metadata(fid, kGroups);
  const auto during = uamc::storage::test::file_bytes(control);
  H5Fclose(fid);
  REQUIRE(during != before);
}
