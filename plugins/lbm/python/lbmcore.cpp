// Python binding of the LBM core (pybind11). Arrays are numpy, SI units, fields of shape
// (nx, ny, nz) or (nx, ny, nz, 3) indexed [i, j, k] (node centred at ((i+1/2) dx, ...)).
// ParameterError -> ValueError; InstabilityError, CheckpointError -> RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "lbm/bandwidth.hpp"
#include "lbm/errors.hpp"
#include "lbm/fluid.hpp"

#ifndef LBMCORE_VERSION
#define LBMCORE_VERSION "unknown"
#endif

namespace py = pybind11;
using namespace lbm;

namespace {

template <class T>
py::array_t<T> to_array(std::vector<T>&& v, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides) {
  auto* p = new std::vector<T>(std::move(v));
  py::capsule cap(p, [](void* q) { delete reinterpret_cast<std::vector<T>*>(q); });
  return py::array_t<T>(shape, strides, p->data(), cap);
}

// Fortran-ordered (i fastest) field of shape (nx, ny, nz[, ncomp]) from a C++ flat vector.
template <class T>
py::array_t<T> field(std::vector<T>&& v, const Fluid& f, int ncomp) {
  const py::ssize_t s = sizeof(T);
  const py::ssize_t nx = f.nx(), ny = f.ny(), nz = f.nz();
  if (ncomp == 1) return to_array(std::move(v), {nx, ny, nz}, {s, s * nx, s * nx * ny});
  const py::ssize_t c = ncomp;
  return to_array(std::move(v), {nx, ny, nz, c}, {s * c, s * c * nx, s * c * nx * ny, s});
}

py::array_t<double> per_sphere(const std::vector<double>& v) {
  std::vector<double> c(v);
  const py::ssize_t n = py::ssize_t(c.size() / 3);
  return to_array(std::move(c), {n, py::ssize_t(3)}, {py::ssize_t(3 * sizeof(double)), py::ssize_t(sizeof(double))});
}

using farr = py::array_t<double, py::array::f_style | py::array::forcecast>;
using carr = py::array_t<double, py::array::c_style | py::array::forcecast>;

void check_shape(const py::array& a, std::vector<py::ssize_t> shape, const char* name) {
  bool ok = a.ndim() == py::ssize_t(shape.size());
  for (std::size_t d = 0; ok && d < shape.size(); ++d) ok = a.shape(d) == shape[d];
  if (!ok) {
    std::string s = "(";
    for (std::size_t d = 0; d < shape.size(); ++d) s += std::to_string(shape[d]) + (d + 1 < shape.size() ? ", " : ")");
    throw ParameterError(std::string(name) + " must have shape " + s);
  }
}

}  // namespace

PYBIND11_MODULE(lbmcore, m) {
  m.doc() = "LBM fluid core (D3Q19, TRT/BGK, Guo forcing, moving spheres), SI units";
  m.attr("__version__") = LBMCORE_VERSION;
  m.attr("population_storage") = kPopulationStorage;  // "double" or "single (float)" (CMake LBM_SINGLE)
  m.def(
      "kernel_isa", []() { return kernel_isa_name(kernel_isa()); },
      "Instruction set of the bulk kernel chosen at run time (widest supported; env LBM_ISA = v2/v3/v4 caps it).");
  m.def(
      "kernel_isa_best", []() { return kernel_isa_name(kernel_isa_best()); },
      "Widest instruction set of the bulk kernel this CPU supports.");
  m.def(
      "bandwidth_test",
      [](std::size_t n_nodes, int threads, int repeats, const std::string& pattern) {
        if (pattern != "kernel" && pattern != "stream" && pattern != "inplace")
          throw ParameterError("bandwidth_test: pattern must be 'kernel', 'stream' or 'inplace'");
        const BandwidthResult r = pattern == "inplace" ? bandwidth_test_inplace(n_nodes, threads, repeats)
                                                       : bandwidth_test(n_nodes, threads, repeats, pattern == "kernel");
        return r.gbps_median;
      },
      py::arg("n_nodes"), py::arg("threads") = 0, py::arg("repeats") = 5, py::arg("pattern") = "kernel",
      py::call_guard<py::gil_scoped_release>(),
      "Kernel-shaped bandwidth test (19 SoA arrays read, 19 written, n_nodes doubles each, first-touch with the "
      "timing loop's static schedule): median GB/s counting 456 B per node (read + write + write-allocate). "
      "pattern='kernel': all 19 arrays per node (38 concurrent streams, the pull kernel's order); "
      "'stream': array by array in blocks of 1024 nodes; 'inplace': ONE block of 19 arrays read and rewritten "
      "per node (the AA kernel's traffic), GB/s counting 304 B per node. threads <= 0: OpenMP default.");

  py::enum_<FaceType>(m, "FaceType")
      .value("Periodic", FaceType::Periodic)
      .value("NoSlip", FaceType::NoSlip)
      .value("MovingWall", FaceType::MovingWall)
      .value("Pressure", FaceType::Pressure);
  py::enum_<Collision>(m, "Collision").value("TRT", Collision::TRT).value("BGK", Collision::BGK);

  py::class_<Face>(m, "Face")
      .def(py::init<>())
      .def_readwrite("type", &Face::type)
      .def_readwrite("velocity", &Face::velocity)
      .def_readwrite("pressure", &Face::pressure)
      .def_static("periodic", &Face::periodic)
      .def_static("no_slip", &Face::no_slip)
      .def_static("moving_wall", &Face::moving_wall, py::arg("ux"), py::arg("uy"), py::arg("uz"))
      .def_static("pressure_outlet", &Face::pressure_outlet, py::arg("p_excess") = 0.0)
      .def("__repr__", [](const Face& f) {
        return std::string("Face(") + face_type_name(f.type) + ")";
      });

  py::class_<FluidParams>(m, "FluidParams")
      .def(py::init<>())
      .def(py::init([](py::kwargs kw) {
        py::object o = py::cast(FluidParams{});
        for (auto item : kw) py::setattr(o, item.first, item.second);
        return o.cast<FluidParams>();
      }))
      .def_readwrite("nx", &FluidParams::nx)
      .def_readwrite("ny", &FluidParams::ny)
      .def_readwrite("nz", &FluidParams::nz)
      .def_readwrite("Lx", &FluidParams::Lx)
      .def_readwrite("Ly", &FluidParams::Ly)
      .def_readwrite("Lz", &FluidParams::Lz)
      .def_readwrite("dx", &FluidParams::dx, "lattice spacing [m]")
      .def_readwrite("dt", &FluidParams::dt, "time step [s]")
      .def_readwrite("rho", &FluidParams::rho, "fluid density [kg/m^3]")
      .def_readwrite("eta", &FluidParams::eta, "DYNAMIC viscosity [Pa s]")
      .def_readwrite("faces", &FluidParams::faces, "6 Face objects: x-, x+, y-, y+, z-, z+")
      .def_readwrite("collision", &FluidParams::collision)
      .def_readwrite("magic", &FluidParams::magic, "TRT magic parameter Lambda")
      .def_readwrite("body_accel", &FluidParams::body_accel, "body force as an ACCELERATION [m/s^2]")
      .def_readwrite("interpolated_bb", &FluidParams::interpolated_bb)
      .def_readwrite("links_per_node", &FluidParams::links_per_node,
                     "half-way sphere links inside the kernel's sweep, solid nodes not updated (LBM_PER_NODE_LINKS overrides)")
      .def_readwrite("radius_shift", &FluidParams::radius_shift, "hydrodynamic radius r + radius_shift dx [dx units], |.| <= 0.5")
      .def_readwrite("average_forces", &FluidParams::average_forces, "forces/torques = mean of the last two steps (Ladd 1994)")
      .def_readwrite("u_max_expected", &FluidParams::u_max_expected, "[m/s], startup log only")
      .def_readwrite("mach_warn", &FluidParams::mach_warn)
      .def_readwrite("mach_abort", &FluidParams::mach_abort)
      .def_readwrite("quiet", &FluidParams::quiet);

  py::class_<Fluid>(m, "Fluid")
      .def(py::init<const FluidParams&>(), py::arg("params"))
      .def_property_readonly("nx", &Fluid::nx)
      .def_property_readonly("ny", &Fluid::ny)
      .def_property_readonly("nz", &Fluid::nz)
      .def_property_readonly("shape", [](const Fluid& f) { return py::make_tuple(f.nx(), f.ny(), f.nz()); })
      .def_property_readonly("dx", &Fluid::dx)
      .def_property_readonly("dt", &Fluid::dt)
      .def_property_readonly("tau", &Fluid::tau)
      .def_property_readonly("omega_minus", &Fluid::omega_minus)
      .def_property_readonly("params", &Fluid::params)
      .def("startup_log", &Fluid::startup_log)
      .def(
          "set_spheres",
          [](Fluid& f, carr pos, carr r, py::object vel, py::object omega, py::object fixed) {
            const py::ssize_t n = r.ndim() == 1 ? r.shape(0) : -1;
            if (n < 0) throw ParameterError("r must be a 1-d array");
            check_shape(pos, {n, 3}, "pos");
            std::vector<double> x(n), y(n), z(n), vx(n, 0.0), vy(n, 0.0), vz(n, 0.0), wx(n, 0.0), wy(n, 0.0), wz(n, 0.0);
            std::vector<std::uint8_t> fx(n, 0);
            auto P = pos.unchecked<2>();
            for (py::ssize_t s = 0; s < n; ++s) {
              x[s] = P(s, 0);
              y[s] = P(s, 1);
              z[s] = P(s, 2);
            }
            if (!vel.is_none()) {
              carr v = vel.cast<carr>();
              check_shape(v, {n, 3}, "vel");
              auto V = v.unchecked<2>();
              for (py::ssize_t s = 0; s < n; ++s) {
                vx[s] = V(s, 0);
                vy[s] = V(s, 1);
                vz[s] = V(s, 2);
              }
            }
            if (!omega.is_none()) {
              carr w = omega.cast<carr>();
              check_shape(w, {n, 3}, "omega");
              auto W = w.unchecked<2>();
              for (py::ssize_t s = 0; s < n; ++s) {
                wx[s] = W(s, 0);
                wy[s] = W(s, 1);
                wz[s] = W(s, 2);
              }
            }
            if (!fixed.is_none()) {
              auto fa = fixed.cast<py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>>();
              check_shape(fa, {n}, "fixed");
              for (py::ssize_t s = 0; s < n; ++s) fx[s] = fa.at(s);
            }
            f.set_spheres(std::size_t(n), x.data(), y.data(), z.data(), r.data(), vx.data(), vy.data(), vz.data(),
                          wx.data(), wy.data(), wz.data(), fx.data());
          },
          py::arg("pos"), py::arg("r"), py::arg("vel") = py::none(), py::arg("omega") = py::none(),
          py::arg("fixed") = py::none(),
          "pos (n,3) [m] in the box frame, r (n,) [m], vel (n,3) [m/s], omega (n,3) [rad/s], fixed (n,) bool")
      .def_property_readonly("n_spheres", &Fluid::n_spheres)
      .def("n_links", &Fluid::n_links)
      .def("step", &Fluid::step, py::arg("n") = 1, py::call_guard<py::gil_scoped_release>())
      .def("failed", &Fluid::failed, "True after a step aborted (the in-place state is that of the failed step; load() or set_equilibrium() to go on)")
      .def("aa_swapped", &Fluid::aa_swapped, "AA layout of the populations: True = the next step is a streaming step")
      .def("links_per_node", &Fluid::links_per_node,
           "True: per-node sphere links (links_per_node / LBM_PER_NODE_LINKS=1, half-way bounce-back)")
      .def("time_step_count", &Fluid::time_step_count)
      .def_property_readonly("time", &Fluid::time)
      .def("forces", [](const Fluid& f) { return per_sphere(f.forces()); }, "(n,3) [N] from the last step")
      .def("torques", [](const Fluid& f) { return per_sphere(f.torques()); }, "(n,3) [N m] about the centres")
      .def("max_mach", &Fluid::max_mach)
      .def("max_mach_seen", &Fluid::max_mach_seen)
      .def("warnings", &Fluid::warnings)
      .def("pressure_field", [](const Fluid& f) { return field(f.pressure_field(), f, 1); }, "excess pressure [Pa]")
      .def("density_field", [](const Fluid& f) { return field(f.density_field(), f, 1); }, "[kg/m^3]")
      .def("velocity_field", [](const Fluid& f) { return field(f.velocity_field(), f, 3); }, "[m/s]")
      .def("solid_field", [](const Fluid& f) {
        std::vector<std::uint8_t> s = f.solid_field();
        std::vector<bool> dummy;
        (void)dummy;
        return field(std::move(s), f, 1);
      }, "uint8, 1 = solid (inside a sphere)")
      .def("layer_profiles", [](const Fluid& f) {
        LayerProfiles P = f.layer_profiles();
        py::dict d;
        d["z"] = py::array_t<double>(P.z.size(), P.z.data());
        d["pressure"] = py::array_t<double>(P.pressure.size(), P.pressure.data());
        d["ux"] = py::array_t<double>(P.ux.size(), P.ux.data());
        d["uy"] = py::array_t<double>(P.uy.size(), P.uy.data());
        d["uz"] = py::array_t<double>(P.uz.size(), P.uz.data());
        d["solid_fraction"] = py::array_t<double>(P.solid_fraction.size(), P.solid_fraction.data());
        return d;
      }, "per z-layer: z [m], mean excess pressure [Pa] and velocity [m/s] over fluid nodes, solid fraction")
      .def("total_mass", &Fluid::total_mass)
      .def("bfl_pending_mass", &Fluid::bfl_pending_mass,
           "[kg] mass the BFL links put in and take out next step (total_mass() - this is conserved)")
      .def("total_momentum", &Fluid::total_momentum)
      .def(
          "set_equilibrium",
          [](Fluid& f, py::object velocity, py::object pressure) {
            const py::ssize_t nx = f.nx(), ny = f.ny(), nz = f.nz();
            std::vector<double> v, p;
            if (!velocity.is_none()) {
              carr a = velocity.cast<carr>();
              check_shape(a, {nx, ny, nz, 3}, "velocity");
              auto A = a.unchecked<4>();
              v.resize(3 * nx * ny * nz);
              for (py::ssize_t k = 0; k < nz; ++k)
                for (py::ssize_t j = 0; j < ny; ++j)
                  for (py::ssize_t i = 0; i < nx; ++i)
                    for (int c = 0; c < 3; ++c) v[3 * (i + nx * (j + ny * k)) + c] = A(i, j, k, c);
            }
            if (!pressure.is_none()) {
              carr a = pressure.cast<carr>();
              check_shape(a, {nx, ny, nz}, "pressure");
              auto A = a.unchecked<3>();
              p.resize(nx * ny * nz);
              for (py::ssize_t k = 0; k < nz; ++k)
                for (py::ssize_t j = 0; j < ny; ++j)
                  for (py::ssize_t i = 0; i < nx; ++i) p[i + nx * (j + ny * k)] = A(i, j, k);
            }
            f.set_equilibrium(v.empty() ? nullptr : v.data(), p.empty() ? nullptr : p.data());
          },
          py::arg("velocity") = py::none(), py::arg("pressure") = py::none())
      .def("set_body_accel", &Fluid::set_body_accel, py::arg("ax"), py::arg("ay"), py::arg("az"))
      .def("save", &Fluid::save, py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def("load", &Fluid::load, py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def("timings", [](const Fluid& f) {
        const StepTimings& t = f.timings();
        py::dict d;
        d["flagging"] = t.flagging;
        d["links"] = t.links;
        d["faces"] = t.faces;
        d["sphere_bc"] = t.sphere_bc;
        d["kernel"] = t.kernel;
        d["guard"] = t.guard;
        d["steps"] = t.steps;
        d["spheres_reflagged"] = t.spheres_reflagged;
        return d;
      })
      .def("reset_timings", &Fluid::reset_timings);
}
