#include "python/src/convert.hpp"

#include <cstring>
#include <opencv2/core.hpp>

#include "core/mat.hpp"

namespace hf::py_api {
namespace {

constexpr const char* kCapsuleName = "handflow.Packet";

py::dtype dtype_of(int depth) {
  switch (depth) {
    case CV_8U:
      return py::dtype::of<uint8_t>();
    case CV_8S:
      return py::dtype::of<int8_t>();
    case CV_16U:
      return py::dtype::of<uint16_t>();
    case CV_16S:
      return py::dtype::of<int16_t>();
    case CV_32S:
      return py::dtype::of<int32_t>();
    case CV_32F:
      return py::dtype::of<float>();
    case CV_64F:
      return py::dtype::of<double>();
    case CV_16F:
      return py::dtype("float16");
  }
  throw py::type_error("image of unknown depth " + std::to_string(depth));
}

// The OpenCV depth of a numpy dtype, or -1.
int depth_of(const py::dtype& d) {
  const char kind = d.kind();
  const auto size = d.itemsize();
  if (kind == 'u' && size == 1) return CV_8U;
  if (kind == 'i' && size == 1) return CV_8S;
  if (kind == 'u' && size == 2) return CV_16U;
  if (kind == 'i' && size == 2) return CV_16S;
  if (kind == 'i' && size == 4) return CV_32S;
  if (kind == 'f' && size == 2) return CV_16F;
  if (kind == 'f' && size == 4) return CV_32F;
  if (kind == 'f' && size == 8) return CV_64F;
  return -1;
}

py::object mat_to_numpy(const Packet& p) {
  const cv::Mat& m = p.get<cv::Mat>();
  if (m.dims > 2) throw py::type_error("images of more than 2 dimensions are not supported");
  std::vector<py::ssize_t> shape{m.rows, m.cols}, strides;
  const int ch = m.channels();
  if (m.empty()) {
    shape = {0, 0};
    strides = {0, 0};
  } else {
    strides = {static_cast<py::ssize_t>(m.step[0]), static_cast<py::ssize_t>(m.step[1])};
  }
  if (ch > 1) {
    shape.push_back(ch);
    strides.push_back(static_cast<py::ssize_t>(m.elemSize1()));
  }
  // The capsule owns a copy of the packet: the pixels stay while numpy holds the array.
  py::capsule owner(new Packet(p), kCapsuleName, [](PyObject* o) {
    delete static_cast<Packet*>(PyCapsule_GetPointer(o, kCapsuleName));
  });
  py::array a(dtype_of(m.depth()), shape, strides, m.data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// The packet behind an array this module made, when the array still shows all of it.
const Packet* own_packet(const py::array& a) {
  PyObject* base = py::detail::array_proxy(a.ptr())->base;
  if (!base || !PyCapsule_IsValid(base, kCapsuleName)) return nullptr;
  const auto* p = static_cast<const Packet*>(PyCapsule_GetPointer(base, kCapsuleName));
  if (!p->holds<cv::Mat>()) return nullptr;
  const cv::Mat& m = p->get<cv::Mat>();
  const bool same = a.data() == m.data && a.ndim() >= 2 && a.shape(0) == m.rows &&
                    a.shape(1) == m.cols && depth_of(a.dtype()) == m.depth() &&
                    (a.ndim() == 2 ? m.channels() == 1 : a.shape(2) == m.channels());
  return same ? p : nullptr;
}

Packet numpy_to_mat(const py::handle& value, const Timestamp& ts, const std::string& what) {
  if (!py::isinstance<py::array>(value))
    throw py::type_error(what + ": expected a numpy array (an image), got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  const auto a = py::reinterpret_borrow<py::array>(value);
  if (const Packet* own = own_packet(a)) return own->with_timestamp(ts);
  const int depth = depth_of(a.dtype());
  if (depth < 0)
    throw py::type_error(what + ": numpy dtype " + std::string(py::str(a.dtype())) +
                         " has no OpenCV image type (use uint8, int8, uint16, int16, int32, "
                         "float16, float32 or float64; a bool mask as .astype(np.uint8) * 255)");
  if (a.ndim() != 2 && a.ndim() != 3)
    throw py::type_error(what +
                         ": expected an array of shape (rows, cols) or (rows, cols, "
                         "channels), got " +
                         std::to_string(a.ndim()) + " dimensions");
  const int ch = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (ch < 1 || ch > CV_CN_MAX)
    throw py::type_error(what + ": " + std::to_string(ch) + " channels is not an image");
  const auto c = py::array::ensure(a, py::array::c_style);
  cv::Mat m(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_MAKETYPE(depth, ch));
  if (!m.empty()) std::memcpy(m.data, c.data(), m.total() * m.elemSize());
  return Packet::make(std::move(m), ts);
}

std::string type_of(const py::handle& v) {
  return py::str(py::type::of(v).attr("__name__"));
}

}  // namespace

py::object json_to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l(j.size());
      for (size_t i = 0; i < j.size(); ++i) l[i] = json_to_python(j[i]);
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = json_to_python(v);
      return d;
    }
    default:
      return py::none();
  }
}

py::object to_python(const Packet& p) {
  if (p.empty()) return py::none();
  if (p.holds<cv::Mat>()) return mat_to_numpy(p);
  // The same JSON form jsonl_writer writes, so a tapped value has the fields of its JSONL line.
  return json_to_python(p.to_json()["value"]);
}

py::object plain_scalar(const py::handle& v) {
  if (py::isinstance(v, py::module_::import("numpy").attr("generic"))) return v.attr("item")();
  return py::reinterpret_borrow<py::object>(v);
}

bool settable_from_python(const std::string& type) {
  return type == "Mat" || type == "bool" || type == "int" || type == "double" || type == "string" ||
         type == "any";
}

Packet from_python(const py::handle& value, const std::string& type, const Timestamp& ts,
                   const std::string& what) {
  if (value.is_none()) return Packet::empty(ts);
  std::string t = type;
  if (t == "any") {
    if (py::isinstance<py::array>(value))
      t = "Mat";
    else if (py::isinstance<py::bool_>(value))
      t = "bool";
    else if (py::isinstance<py::int_>(value))
      t = "int";
    else if (py::isinstance<py::float_>(value))
      t = "double";
    else if (py::isinstance<py::str>(value))
      t = "string";
    else
      throw py::type_error(what + ": cannot make a packet from a " + type_of(value) +
                           " (a numpy array, bool, int, float or str, or None for empty)");
  }
  auto expect = [&](bool ok, const char* wanted) {
    if (!ok)
      throw py::type_error(what + ": the port's type is " + type + ", which takes " + wanted +
                           ", got " + type_of(value));
  };
  if (t == "Mat") return numpy_to_mat(value, ts, what);
  if (t == "bool") {
    expect(py::isinstance<py::bool_>(value), "a bool");
    return Packet::make(value.cast<bool>(), ts);
  }
  // numpy's scalars count: np.int64 has __index__, np.float32 __float__.
  const bool is_bool = py::isinstance<py::bool_>(value) || type_of(value) == "bool_";
  const bool is_array = py::isinstance<py::array>(value);
  if (t == "int") {
    expect(PyIndex_Check(value.ptr()) && !is_bool && !is_array, "an int");
    return Packet::make(py::cast<int64_t>(value), ts);
  }
  if (t == "double") {
    expect((PyFloat_Check(value.ptr()) || PyIndex_Check(value.ptr()) ||
            py::hasattr(value, "__float__")) &&
               !is_bool && !is_array && !py::isinstance<py::str>(value),
           "a float");
    return Packet::make(py::cast<double>(value), ts);
  }
  if (t == "string") {
    expect(py::isinstance<py::str>(value), "a str");
    return Packet::make(value.cast<std::string>(), ts);
  }
  throw py::type_error(what + ": packets of type " + type +
                       " cannot be made from Python (it has no reader; Python makes Mat, bool, "
                       "int, double and string packets)");
}

}  // namespace hf::py_api
