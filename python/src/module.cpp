// graspga._graspga: the C++ side of `import graspga` (python/graspga/__init__.py is the
// user-facing layer). Thin: options are the pipeline's params, bound by their own protocol
// (graspga/core/params.hpp: the same names, units, ranges and --config as the CLI's), the work
// is the pipeline's, and results cross as the grasps.json text the CLI writes. Every
// graspga::Error becomes the Python exception of its kind; the GIL is released while a scene
// is perceived and planned.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/output_folder.hpp"
#include "graspga/perception/camera.hpp"
#include "graspga/perception/input.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/pipeline/exit_codes.hpp"
#include "graspga/pipeline/outputs.hpp"
#include "graspga/pipeline/params.hpp"
#include "graspga/pipeline/pipeline.hpp"
#include "graspga/planner/hand/hand_model.hpp"

namespace py = pybind11;
using namespace graspga;

namespace {

// --- exceptions ---------------------------------------------------------------------------

/// The Python exception classes, one per ErrorKind, under graspga.Error (set at import).
struct ErrorTypes {
  PyObject* base = nullptr;
  PyObject* kinds[7] = {};
};
ErrorTypes g_errors;

// --- options --------------------------------------------------------------------------------

/// A plan's options, from the arguments the Python layer built from keyword arguments
/// (`max_q=30` -> `--max-q 30`), bound by the params' protocol; the hand loaded once.
class PlannerCore {
 public:
  explicit PlannerCore(const std::vector<std::string>& args) {
    params_ = params_from_args(args, &named_);
    hand_path_ = find_hand(params_.hand);
    hand_ = std::make_unique<HandModel>(load_hand(hand_path_));
  }

  /// The options in force, as `graspga plan --print-config` prints them.
  std::string describe() const { return describe_params(params_, named_); }
  const HandModel& hand() const { return *hand_; }

  /// Perception params for files (`paths`: one input or several views, `pose_files` as the
  /// CLI's --poses) or for arrays (`paths` empty; `views_in_memory` of them).
  PerceptionParams perception_for(std::vector<std::string> paths, const std::vector<std::string>& pose_files,
                                  const std::string& intrinsics_path, const std::string& rgb_path,
                                  std::optional<double> depth_scale, std::size_t views_in_memory = 0) const {
    PipelineParams p = params_;
    PerceptionParams& po = p.perception;
    po.inputs = std::move(paths);
    po.poses = pose_files;
    po.views_in_memory = views_in_memory;
    if (!intrinsics_path.empty()) po.input.intrinsics_path = intrinsics_path;
    if (!rgb_path.empty()) po.input.rgb_path = rgb_path;
    if (depth_scale) po.input.depth_units_per_m = *depth_scale;
    return plan_perception(p);
  }
  /// The depth scale in force: the call's, else the Planner's `depth_scale` option.
  double depth_scale(std::optional<double> given) const {
    return given ? *given : params_.perception.input.depth_units_per_m;
  }

  /// The output folder of `out` (nullopt for ""), checked before any work as the CLI's
  /// --out is: writable, and never over an input or a file graspga did not write.
  std::optional<OutputFolder> output_folder(const std::string& out, const PerceptionParams& po) const {
    if (out.empty()) return std::nullopt;
    return OutputFolder(out, plan_outputs(), input_files(po, {params_.config, hand_path_, hand_->urdf_path}));
  }

  /// Perceives and plans: grasps.json's text, and when no pregrasp was found the message of
  /// the error `plan` ends with. With `out`, the CLI's files are written there first
  /// (grasps.json's timings then count the writing).
  std::pair<std::string, std::string> plan(const PerceptionParams& po, Source source,
                                           std::chrono::steady_clock::time_point t0, const std::string& out) const {
    std::optional<OutputFolder> folder = output_folder(out, po);
    Perceived perceived = perceive_source(po, std::move(source));
    if (perceived.target < 0) throw Error(ErrorKind::kUsage, perceived.target_error);
    const auto products = plan_perceived(po, params_.planner, *hand_, std::move(perceived));
    nlohmann::json j;
    if (folder) {
      j = write_plan_outputs(*folder, *products, t0);
    } else {
      j = products->grasps;
      const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      j["timings_ms"] = products->timings(0.0, total_ms);
    }
    std::string error;
    if (products->result.status == PlanStatus::kNoPregrasp) error = no_pregrasp_error(products->result).what();
    return {j.dump(2) + '\n', error};
  }

 private:
  PipelineParams params_;
  std::set<std::string> named_;
  std::string hand_path_;
  std::unique_ptr<HandModel> hand_;
};

/// `graspga segment`'s options (perception only), bound the same way; `paths` and
/// `pose_files` as the CLI's INPUT and --poses (empty for arrays).
PerceptionParams segment_options(const std::vector<std::string>& args, std::vector<std::string> paths,
                                 const std::vector<std::string>& pose_files, std::optional<double> depth_scale,
                                 std::size_t views_in_memory = 0) {
  PerceptionParams po = perception_from_args(args);
  po.inputs = std::move(paths);
  po.poses = pose_files;
  po.views_in_memory = views_in_memory;
  if (depth_scale) po.input.depth_units_per_m = *depth_scale;
  po.finalize();
  return po;
}

// --- arrays -----------------------------------------------------------------------------------

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using U8Array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

CameraIntrinsics intrinsics_from(const py::object& K_obj) {
  const auto K = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(K_obj);
  if (!K || K.ndim() != 2 || K.shape(0) != 3 || K.shape(1) != 3)
    throw Error(ErrorKind::kBadInput, "K: expected a 3x3 camera matrix [[fx,0,cx],[0,fy,cy],[0,0,1]] in pixels");
  CameraIntrinsics c;
  c.fx = K.at(0, 0);
  c.fy = K.at(1, 1);
  c.cx = K.at(0, 2);
  c.cy = K.at(1, 2);
  return c;
}

RgbImage rgb_from(const py::object& obj, int width, int height) {
  RgbImage rgb;
  if (obj.is_none()) return rgb;
  const auto a = U8Array::ensure(obj);
  if (!a || a.ndim() != 3 || a.shape(2) != 3)
    throw Error(ErrorKind::kBadInput, "rgb: expected an H x W x 3 array of 8-bit R, G, B");
  if (a.shape(0) != height || a.shape(1) != width)
    throw Error(ErrorKind::kBadInput, "rgb: the colour image is " + std::to_string(a.shape(1)) + "x" +
                                          std::to_string(a.shape(0)) + " but the depth or points array is " +
                                          std::to_string(width) + "x" + std::to_string(height));
  rgb.width = width;
  rgb.height = height;
  rgb.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const std::uint8_t* p = a.data();
  for (std::size_t i = 0; i < rgb.pixels.size(); ++i) rgb.pixels[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return rgb;
}

/// An input from numpy: an H x W depth array (float metres, or integer units with
/// depth_scale units per metre) with K, or N x 3 / H x W x 3 points in metres.
LoadedInput input_from_arrays(const py::array& data, const py::object& K, const py::object& rgb, double depth_scale) {
  if (data.ndim() == 2 && data.shape(1) == 3 && K.is_none()) {  // N x 3 points
    const auto a = FloatArray::ensure(data);
    Cloud c;
    c.width = static_cast<int>(a.shape(0));
    c.height = 1;
    c.points.resize(static_cast<std::size_t>(a.shape(0)));
    for (std::size_t i = 0; i < c.points.size(); ++i) c.points[i] = {a.at(i, 0), a.at(i, 1), a.at(i, 2)};
    if (!rgb.is_none()) throw Error(ErrorKind::kBadInput, "rgb: colours go with an H x W depth or points array");
    return make_cloud_input(std::move(c));
  }
  if (data.ndim() == 3 && data.shape(2) == 3) {  // H x W x 3 organized points
    const auto a = FloatArray::ensure(data);
    Cloud c;
    c.height = static_cast<int>(a.shape(0));
    c.width = static_cast<int>(a.shape(1));
    c.points.resize(static_cast<std::size_t>(a.shape(0) * a.shape(1)));
    const float* p = a.data();
    for (std::size_t i = 0; i < c.points.size(); ++i) c.points[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    RgbImage colours = rgb_from(rgb, c.width, c.height);
    return make_cloud_input(std::move(c), std::move(colours));
  }
  if (data.ndim() != 2)
    throw Error(ErrorKind::kBadInput,
                "input array: expected an H x W depth image, N x 3 points or H x W x 3 points, got " +
                    std::to_string(data.ndim()) + " dimensions");
  if (K.is_none())
    throw Error(ErrorKind::kBadInput,
                "a depth array needs K, the 3x3 camera matrix in pixels (graspga.load_intrinsics)");
  if (!(depth_scale > 0) || !std::isfinite(depth_scale))
    throw Error(ErrorKind::kUsage, "depth_scale must be > 0 (units per metre), got " + std::to_string(depth_scale));
  DepthImage d;
  d.height = static_cast<int>(data.shape(0));
  d.width = static_cast<int>(data.shape(1));
  const char kind = data.dtype().kind();
  if (kind != 'u' && kind != 'i' && kind != 'f')
    throw Error(ErrorKind::kBadInput,
                std::string("depth array: expected float metres or integer units, got dtype kind '") + kind + "'");
  const bool integral = kind != 'f';
  const auto a = FloatArray::ensure(data);
  d.depth_m.assign(a.data(), a.data() + a.size());
  if (integral) {  // as load_depth_image() scales a 16-bit file, so that both give the same metres
    const float scale = static_cast<float>(1.0 / depth_scale);
    for (float& z : d.depth_m) z *= scale;
  }
  RgbImage colours = rgb_from(rgb, d.width, d.height);
  const CameraIntrinsics intrinsics = intrinsics_from(K);
  return make_depth_input(std::move(d), intrinsics, std::move(colours));
}

/// Camera poses X_WC from Python: 4 x 4 arrays, each checked as a pose file is (rigid_pose()).
std::vector<Eigen::Isometry3d> poses_from(const py::list& poses) {
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const std::string what = "poses[" + std::to_string(k) + "]";
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses[k]);
    if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
      throw Error(ErrorKind::kBadInput, what + ": expected a 4 x 4 camera pose X_WC (metres)");
    Eigen::Matrix4d m;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m(i, j) = a.at(i, j);
    out.push_back(rigid_pose(m, what));
  }
  return out;
}

/// Several views given as arrays (read from numpy: the GIL held), with one 4 x 4 pose X_WC
/// each; at least two.
Source views_from_arrays(const py::list& data, const py::list& Ks, const py::list& rgbs,
                         const py::list& pose_matrices, double depth_scale) {
  if (data.size() < 2) throw Error(ErrorKind::kUsage, "several views: give at least 2 arrays");
  if (pose_matrices.size() != data.size())
    throw Error(ErrorKind::kBadInput, std::to_string(data.size()) + " views given as arrays with " +
                                          std::to_string(pose_matrices.size()) +
                                          " poses: give poses=[X_WC, ...], one 4 x 4 camera pose per view");
  Source v;
  for (std::size_t k = 0; k < data.size(); ++k)
    v.inputs.push_back(input_from_arrays(data[k].cast<py::array>(), Ks[k], rgbs[k], depth_scale));
  v.X_WC = poses_from(pose_matrices);
  return v;
}

py::array_t<float> points_array(const std::vector<Eigen::Vector3f>& pts) {
  py::array_t<float> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = pts[i][k];
  return a;
}

py::array_t<float> vec3(const Eigen::Vector3f& v) {
  py::array_t<float> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_at(k) = v[k];
  return a;
}

/// segment()'s result: the scene as a dict of plain values and numpy arrays.
py::dict scene_dict(const Perceived& p) {
  const Scene& s = p.scene;
  py::dict d;
  d["has_table"] = s.has_table;
  if (s.has_table) {
    py::dict plane;
    plane["normal_C"] = vec3(s.plane.normal_C);
    plane["d_m"] = s.plane.d;
    d["plane"] = plane;
  } else {
    d["plane"] = py::none();
  }
  d["plane_report"] = s.plane_report;
  d["table_hull_C"] = points_array(s.table_hull_C);
  const Cloud& c = p.input.cloud;
  py::array_t<std::uint16_t> labels(c.organized()
                                        ? std::vector<py::ssize_t>{c.height, c.width}
                                        : std::vector<py::ssize_t>{static_cast<py::ssize_t>(s.labels.size())});
  std::copy(s.labels.begin(), s.labels.end(), labels.mutable_data());
  d["labels"] = labels;
  py::list objects;
  for (const auto& o : s.objects) {
    py::dict od;
    od["id"] = o.id;
    od["status"] = std::string(o.status());
    od["cut_by"] = o.cut_by;
    od["points_C"] = points_array(o.points_C);
    od["normals_C"] = points_array(o.normals_C);
    od["centroid_C"] = vec3(o.centroid_C);
    od["bbox_min_C"] = vec3(o.bbox_min_C);
    od["bbox_max_C"] = vec3(o.bbox_max_C);
    od["height_m"] = o.height_m;
    od["input_point_count"] = o.input_point_count;
    objects.append(od);
  }
  d["objects"] = objects;
  d["target"] = p.target;
  d["target_error"] = p.target_error;
  d["warnings"] = p.warnings;
  d["points"] = c.size();
  if (!p.views.empty()) {  // several views: F (the first camera's frame, the scene's frame) in W
    py::array_t<double> X({py::ssize_t{4}, py::ssize_t{4}});
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) X.mutable_at(i, j) = p.X_WF(i, j);
    d["X_WF"] = X;
  } else {
    d["X_WF"] = py::none();
  }
  d["organized"] = c.organized();
  return d;
}

}  // namespace

PYBIND11_MODULE(_graspga, m) {
  m.doc() = "graspga's C++ core (use the graspga package)";

  // The exception classes: graspga.Error(RuntimeError) and one subclass per kind, each with
  // `kind` (a name) and `exit_code` (the CLI's, docs/cli.md).
  g_errors.base = PyErr_NewExceptionWithDoc("graspga.Error",
                                            "A graspga error; `kind` names it, `exit_code` is the CLI's code for it.",
                                            PyExc_RuntimeError, nullptr);
  py::handle base(g_errors.base);
  base.attr("kind") = "internal";
  base.attr("exit_code") = 1;
  m.attr("Error") = base;
  // One row a kind: its class and its `kind` name.
  const struct {
    ErrorKind kind;
    const char* name;
    const char* kind_name;
  } kinds[] = {{ErrorKind::kUsage, "UsageError", "usage"},
               {ErrorKind::kBadInput, "BadInputError", "bad_input"},
               {ErrorKind::kEmptyCloud, "EmptyCloudError", "empty_cloud"},
               {ErrorKind::kNoPlane, "NoPlaneError", "no_plane"},
               {ErrorKind::kNoObject, "NoObjectError", "no_object"},
               {ErrorKind::kOutput, "OutputError", "output"},
               {ErrorKind::kNoPregrasp, "NoPregraspError", "no_pregrasp"}};
  for (const auto& [kind, name, kind_name] : kinds) {
    PyObject* bases = kind == ErrorKind::kUsage || kind == ErrorKind::kBadInput
                          ? PyTuple_Pack(2, g_errors.base, PyExc_ValueError)
                          : PyTuple_Pack(1, g_errors.base);
    PyObject* t = PyErr_NewException((std::string("graspga.") + name).c_str(), bases, nullptr);
    Py_DECREF(bases);
    py::handle h(t);
    h.attr("kind") = kind_name;
    h.attr("exit_code") = exit_code(kind);
    m.attr(name) = h;
    g_errors.kinds[static_cast<int>(kind)] = t;
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(g_errors.kinds[static_cast<int>(e.kind())], e.what());
    }
  });

  py::class_<PlannerCore>(m, "PlannerCore")
      .def(py::init<const std::vector<std::string>&>(), py::arg("args"))
      .def("describe", &PlannerCore::describe)
      .def_property_readonly("hand_name", [](const PlannerCore& c) { return c.hand().name; })
      .def_property_readonly("dof_names",
                             [](const PlannerCore& c) {
                               std::vector<std::string> names;
                               for (const auto& d : c.hand().dofs) names.push_back(d.name);
                               return names;
                             })
      .def(
          "plan_file",
          [](const PlannerCore& c, const std::string& path, const std::string& intrinsics, const std::string& rgb,
             std::optional<double> depth_scale, const std::string& out) {
            const auto t0 = std::chrono::steady_clock::now();
            py::gil_scoped_release release;
            const PerceptionParams po = c.perception_for({path}, {}, intrinsics, rgb, depth_scale);
            return c.plan(po, {}, t0, out);
          },
          py::arg("path"), py::arg("intrinsics") = "", py::arg("rgb") = "", py::arg("depth_scale") = py::none(),
          py::arg("out") = "")
      .def(
          "plan_arrays",
          [](const PlannerCore& c, const py::array& data, const py::object& K, const py::object& rgb,
             std::optional<double> depth_scale, const std::string& out) {
            const auto t0 = std::chrono::steady_clock::now();
            Source source;  // read from numpy with the GIL
            source.inputs.push_back(input_from_arrays(data, K, rgb, c.depth_scale(depth_scale)));
            py::gil_scoped_release release;
            const PerceptionParams po = c.perception_for({}, {}, "", "", std::nullopt);
            return c.plan(po, std::move(source), t0, out);
          },
          py::arg("data"), py::arg("K") = py::none(), py::arg("rgb") = py::none(), py::arg("depth_scale") = py::none(),
          py::arg("out") = "")
      .def(
          "plan_views",
          [](const PlannerCore& c, const std::vector<std::string>& paths, const std::vector<std::string>& pose_files,
             const py::list& pose_matrices, const std::string& intrinsics, std::optional<double> depth_scale,
             const std::string& out) {
            const auto t0 = std::chrono::steady_clock::now();
            if (paths.size() < 2) throw Error(ErrorKind::kUsage, "several views: give at least 2 inputs");
            Source source;
            source.X_WC = poses_from(pose_matrices);  // with the GIL
            py::gil_scoped_release release;
            const PerceptionParams po = c.perception_for(paths, pose_files, intrinsics, "", depth_scale);
            return c.plan(po, std::move(source), t0, out);
          },
          py::arg("paths"), py::arg("pose_files"), py::arg("pose_matrices"), py::arg("intrinsics") = "",
          py::arg("depth_scale") = py::none(), py::arg("out") = "")
      .def(
          "plan_view_arrays",
          [](const PlannerCore& c, const py::list& data, const py::list& Ks, const py::list& rgbs,
             const py::list& pose_matrices, std::optional<double> depth_scale, const std::string& out) {
            const auto t0 = std::chrono::steady_clock::now();
            Source source = views_from_arrays(data, Ks, rgbs, pose_matrices, c.depth_scale(depth_scale));
            py::gil_scoped_release release;
            const PerceptionParams po = c.perception_for({}, {}, "", "", std::nullopt, source.inputs.size());
            return c.plan(po, std::move(source), t0, out);
          },
          py::arg("data"), py::arg("K"), py::arg("rgb"), py::arg("pose_matrices"), py::arg("depth_scale") = py::none(),
          py::arg("out") = "");

  // segment(): files or arrays, one input or several views; `args` the perception options.
  m.def(
      "segment_file",
      [](const std::string& path, std::vector<std::string> args, const std::string& intrinsics,
         const std::string& rgb, std::optional<double> depth_scale) {
        Perceived p;
        {
          py::gil_scoped_release release;
          if (!intrinsics.empty()) args.insert(args.end(), {"--intrinsics", intrinsics});
          if (!rgb.empty()) args.insert(args.end(), {"--rgb", rgb});
          p = perceive_source(segment_options(args, {path}, {}, depth_scale));
        }
        return scene_dict(p);
      },
      py::arg("path"), py::arg("args"), py::arg("intrinsics") = "", py::arg("rgb") = "",
      py::arg("depth_scale") = py::none());
  m.def(
      "segment_arrays",
      [](const py::array& data, const std::vector<std::string>& args, const py::object& K, const py::object& rgb,
         std::optional<double> depth_scale) {
        const PerceptionParams po = segment_options(args, {}, {}, depth_scale);
        Source source;
        source.inputs.push_back(input_from_arrays(data, K, rgb, po.input.depth_units_per_m));
        Perceived p;
        {
          py::gil_scoped_release release;
          p = perceive_source(po, std::move(source));
        }
        return scene_dict(p);
      },
      py::arg("data"), py::arg("args"), py::arg("K") = py::none(), py::arg("rgb") = py::none(),
      py::arg("depth_scale") = py::none());
  m.def(
      "segment_views",
      [](const std::vector<std::string>& paths, const std::vector<std::string>& pose_files,
         const py::list& pose_matrices, std::vector<std::string> args, const std::string& intrinsics,
         std::optional<double> depth_scale) {
        if (paths.size() < 2) throw Error(ErrorKind::kUsage, "several views: give at least 2 inputs");
        Source source;
        source.X_WC = poses_from(pose_matrices);
        Perceived p;
        {
          py::gil_scoped_release release;
          if (!intrinsics.empty()) args.insert(args.end(), {"--intrinsics", intrinsics});
          p = perceive_source(segment_options(args, paths, pose_files, depth_scale), std::move(source));
        }
        return scene_dict(p);
      },
      py::arg("paths"), py::arg("pose_files"), py::arg("pose_matrices"), py::arg("args"), py::arg("intrinsics") = "",
      py::arg("depth_scale") = py::none());
  m.def(
      "segment_view_arrays",
      [](const py::list& data, const py::list& Ks, const py::list& rgbs, const py::list& pose_matrices,
         const std::vector<std::string>& args, std::optional<double> depth_scale) {
        const PerceptionParams po = segment_options(args, {}, {}, depth_scale, data.size());
        Source source = views_from_arrays(data, Ks, rgbs, pose_matrices, po.input.depth_units_per_m);
        Perceived p;
        {
          py::gil_scoped_release release;
          p = perceive_source(po, std::move(source));
        }
        return scene_dict(p);
      },
      py::arg("data"), py::arg("K"), py::arg("rgb"), py::arg("pose_matrices"), py::arg("args"),
      py::arg("depth_scale") = py::none());

  m.def(
      "load_depth",
      [](const std::string& path, double depth_scale) {
        DepthImage d;
        {
          py::gil_scoped_release release;
          d = load_depth_image(path, depth_scale);
        }
        py::array_t<float> a({d.height, d.width});
        std::copy(d.depth_m.begin(), d.depth_m.end(), a.mutable_data());
        return a;
      },
      py::arg("path"), py::arg("depth_scale") = 1000.0);
  m.def(
      "load_rgb",
      [](const std::string& path) {
        const RgbImage img = load_rgb_image(path);
        py::array_t<std::uint8_t> a({img.height, img.width, 3});
        std::uint8_t* p = a.mutable_data();
        for (std::size_t i = 0; i < img.pixels.size(); ++i) {
          p[3 * i] = img.pixels[i][0];
          p[3 * i + 1] = img.pixels[i][1];
          p[3 * i + 2] = img.pixels[i][2];
        }
        return a;
      },
      py::arg("path"));
  m.def(
      "load_intrinsics",
      [](const std::string& path) {
        const CameraIntrinsics K = load_intrinsics(path);
        py::array_t<double> a({3, 3});
        auto v = a.mutable_unchecked<2>();
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) v(i, j) = 0;
        v(0, 0) = K.fx;
        v(1, 1) = K.fy;
        v(0, 2) = K.cx;
        v(1, 2) = K.cy;
        v(2, 2) = 1;
        return py::make_tuple(a, K.width, K.height);
      },
      py::arg("path"));
  m.def(
      "load_points",
      [](const std::string& path) {
        Cloud c;
        {
          py::gil_scoped_release release;
          InputSpec spec;
          spec.path = path;
          if (input_kind(path) == InputKind::kDepthImage)
            throw Error(ErrorKind::kUsage, path + ": a depth image; use load_depth() and load_intrinsics()");
          c = load_input(spec).cloud;
        }
        py::array_t<float> a = points_array(c.points);
        if (c.organized()) return py::array_t<float>(a.reshape({c.height, c.width, 3}));
        return a;
      },
      py::arg("path"));
}
