// Result records and conversions between numpy/Python values and Eigen.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "common.h"

namespace shipstab::python {

py::object make_record(std::string_view kind, const py::dict& fields) {
  const py::object cls = py::module_::import("shipstab._records").attr(py::str(std::string(kind)));
  return cls(**fields);
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) view(i, j) = m(i, j);
  return out;
}

py::array_t<double> vec_to_numpy(const Vec3& v) {
  py::array_t<double> out(3);
  for (py::ssize_t i = 0; i < 3; ++i) out.mutable_at(i) = v(i);
  return out;
}

py::array_t<std::complex<double>> to_numpy(const std::vector<std::complex<double>>& v) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out.mutable_at(static_cast<py::ssize_t>(i)) = v[i];
  return out;
}

py::dict inputs_dict(const Model& model, const InputVec& input) {
  py::dict out;
  for (int i = 0; i < model.input_count() && i < input.size(); ++i)
    out[py::str(std::string(model.inputs()[static_cast<std::size_t>(i)].name))] = input(i);
  return out;
}

double to_double(const py::handle& value, std::string_view what) {
  double x = 0.0;
  try {
    x = py::cast<double>(value);
  } catch (const py::cast_error&) {
    throw InvalidInput(
        fmt::format("{}: expected a number, got {}", what, std::string(py::str(py::repr(value)))));
  }
  require_finite(x, std::string(what));
  return x;
}

Vec3 to_vec3(const py::handle& value, std::string_view what) {
  const auto text = [&] { return std::string(py::str(py::repr(value))); };
  if (py::isinstance<py::str>(value) || !py::hasattr(value, "__len__") || py::len(value) != 3)
    throw InvalidInput(fmt::format("{}: expected 3 numbers, got {}", what, text()));
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i)
    out(static_cast<Eigen::Index>(i)) = to_double(value[py::int_(i)], what);
  return out;
}

Current to_current(const py::handle& value) {
  if (value.is_none()) return Current{};
  if (!py::isinstance<py::sequence>(value) || py::len(value) != 2)
    throw InvalidInput("current: expected (speed [m/s], direction [rad]), got " +
                       std::string(py::str(py::repr(value))));
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(value);
  const Current c{to_double(seq[0], "current speed"), to_double(seq[1], "current direction")};
  if (c.speed < 0.0)
    throw InvalidInput(fmt::format("current speed must be >= 0 m/s, got {}", c.speed));
  if (std::abs(c.direction) > std::numbers::pi)
    throw InvalidInput(
        fmt::format("current direction must be in [-pi, pi] rad, got {}", c.direction));
  return c;
}

std::vector<int> apply_inputs(const Model& model, const py::handle& inputs, std::string_view what,
                              InputVec& input) {
  std::vector<int> set;
  if (inputs.is_none()) return set;
  if (!py::isinstance<py::dict>(inputs))
    throw InvalidInput(
        fmt::format("{}: expected a dict {{name: value}} (inputs: {})", what, model.input_names()));
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(inputs)) {
    const std::string name = py::cast<std::string>(py::str(key));
    const int index = model.input_index(name, what);
    const InputInfo& info = model.inputs()[static_cast<std::size_t>(index)];
    const double x = to_double(value, fmt::format("{} {}", what, name));
    if (!(x >= info.lower && x <= info.upper))
      throw InvalidInput(fmt::format("{} {}={}: outside the input's range [{}, {}] {}", what, name,
                                     x, info.lower, info.upper, info.unit));
    input(index) = x;
    set.push_back(index);
  }
  return set;
}

}  // namespace shipstab::python
