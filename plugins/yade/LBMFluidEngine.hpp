// LBMFluidEngine: the project's lattice-Boltzmann fluid (plugins/lbm) as an ordinary YADE
// engine. Put it after the InteractionLoop and before the NewtonIntegrator:
//   O.engines = [ForceResetter(), InsertionSortCollider(...), InteractionLoop(...),
//                LBMFluidEngine(dx=..., zBottom=..., zTop=...), NewtonIntegrator(gravity=g)]
#pragma once
#include <core/Body.hpp>
#include <core/GlobalEngine.hpp>
#include <memory>
#include <vector>

namespace lbm {
class Fluid;
}

namespace yade {

class LBMFluidEngine : public GlobalEngine {
public:
	void action() override;

	// Python API (numpy arrays, SI; fields are indexed [i, j, k], node (i,j,k) centred at
	// ((i+1/2) dx, (j+1/2) dx, zBottom + (k+1/2) dx)).
	boost::python::object pressureField();
	boost::python::object velocityField();
	boost::python::object solidField();
	boost::python::dict   profiles();
	boost::python::object hydroForces();
	boost::python::object hydroTorques();
	void                  saveFluid(const std::string& path);
	void                  loadFluid(const std::string& path);
	std::string           startupLog();
	void                  build();

	std::shared_ptr<lbm::Fluid> fluid; // not serialized: rebuilt from the attributes (or loadFluid)

private:
	void              buildFluid();
	void              gatherSpheres();
	void              requireFluid(const char* what);
	std::vector<double>     x_, y_, z_, r_, vx_, vy_, vz_, wx_, wy_, wz_;
	std::vector<uint8_t>    fixed_;
	std::vector<Vector3r>   force_, torque_;


	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(LBMFluidEngine, GlobalEngine,
		"Lattice-Boltzmann fluid (D3Q19, TRT or BGK, momentum-exchange bounce-back on moving "
		"spheres) of the immersed-avalanches project, coupled to the :yref:`Sphere` bodies of the "
		"scene.\n\n"
		"*Domain*: the periodic cell (``O.periodic = True``; the cell must not be sheared) gives the "
		"lattice in x and y, which are periodic for the fluid too; in z the lattice spans "
		":yref:`LBMFluidEngine.zBottom` .. :yref:`LBMFluidEngine.zTop`. Both lengths must be whole "
		"numbers of :yref:`LBMFluidEngine.dx` (within 1e-9 relative). The bottom face is a no-slip "
		"wall, the top face is :yref:`LBMFluidEngine.top` (constant excess pressure 0, fluid may "
		"enter or leave, by default).\n\n"
		"*Particles*: every body with a :yref:`Sphere` shape is a moving solid sphere; non-dynamic "
		"spheres (``fixed=True``, e.g. the rough base) are immobile walls. Spheres crossing a "
		"periodic face are seen on both sides.\n\n"
		"*Sub-cycling*: one fluid step every :yref:`LBMFluidEngine.substeps` DEM steps; the fluid "
		"time step is substeps*O.dt exactly. The hydrodynamic force and torque of the last fluid "
		"step are added to every dynamic sphere at every DEM step in between (held constant, as "
		"in the paper).\n\n"
		"*Buoyancy* (docs/physics.md section 1): the fluid carries no body force, so the pressure it computes "
		"is directly the excess pore pressure; if :yref:`LBMFluidEngine.buoyancy` is set, every "
		"dynamic sphere receives the Archimedes force -rho V g, with g the gravity of the "
		"scene's :yref:`NewtonIntegrator`, so that it carries its buoyant weight "
		"(rho_s - rho) V g.\n\n"
		"*State*: the attributes are saved with the scene (``O.save``); the fluid state is not "
		"(it is large): save it with :yref:`LBMFluidEngine.saveFluid` and restore it with "
		":yref:`LBMFluidEngine.loadFluid` after ``O.load``.",
		((Real, dx, 0, , "Lattice spacing [m]; > 0. The paper uses d/10."))
		((Real, latticeVelocity, 3.0, , "Lattice velocity c = dx/dt_LBM [m/s], used to derive the fluid time step when :yref:`LBMFluidEngine.substeps` is 0 (paper: 3 m/s)."))
		((int, substeps, 0, , "DEM steps per fluid step [-]; 0 = derived at the first step as round(dx/(latticeVelocity O.dt)), at least 1."))
		((Real, rho, 1000.0, , "Fluid density [kg/m^3]."))
		((Real, eta, 0.025, , "Dynamic viscosity of the fluid [Pa s]; tau = 3 eta dt_LBM/(rho dx^2) + 1/2 must exceed 0.5."))
		((Real, zBottom, 0.0, , "Height of the bottom no-slip wall of the fluid [m]."))
		((Real, zTop, 0.0, , "Height of the top face of the fluid [m]; zTop - zBottom must be a whole number of dx."))
		((std::string, top, "pressure", , "Top face: ``pressure`` (constant excess pressure 0, zero tangential velocity, open to in/outflow), ``noslip``, or ``periodic`` (then :yref:`LBMFluidEngine.bottom` must be ``periodic`` too; for tests)."))
		((std::string, bottom, "noslip", , "Bottom face: ``noslip`` or ``periodic`` (with a periodic top; for tests)."))
		((Vector3r, fluidAccel, Vector3r::Zero(), , "Body force on the fluid as an acceleration [m/s^2] (Guo forcing). Zero in the avalanche runs (docs/physics.md section 1); used by tests (e.g. the momentum balance through a fixed bed)."))
		((std::string, collision, "TRT", , "Collision operator: ``TRT`` or ``BGK``."))
		((Real, magic, 3.0 / 16.0, , "TRT magic parameter Lambda [-] (3/16: wall position independent of viscosity)."))
		((bool, interpolated, false, , "Linear interpolated bounce-back (Bouzidi-Firdaouss-Lallemand 2001) on the sphere links, mass-balanced per sphere (plugins/lbm/README.md)."))
		((bool, linksPerNode, false, Attr::noSave, "Half-way bounce-back links evaluated per node inside the bulk kernel's sweep, solid nodes not updated (``lbm::FluidParams::links_per_node``, plugins/lbm/README.md) [-]: the same fluid as the separate half-way pass to round-off, forces and torques within 1e-3 of it and faster than it (bench/bench_lbm.py; docs/performance.md). Half-way only: with :yref:`LBMFluidEngine.interpolated` the BFL separate pass is kept (the startup log says which is in use). The environment variable ``LBM_PER_NODE_LINKS=1`` / ``0`` overrides it. Read when the fluid is built; not saved with the scene (as :yref:`LBMFluidEngine.threads`, so that scenes saved before it existed still load): set it again after :yref:`O.load`, before :yref:`LBMFluidEngine.loadFluid`."))
		((Real, radiusShift, 0.0, , "Hydrodynamic radius: the fluid sees each sphere with radius r + radiusShift dx [lattice spacings, -0.5 .. 0.5]; a calibration of the permeability at a coarse lattice (cases/permeability)."))
		((bool, averageForces, true, , "Hydrodynamic force and torque on each sphere [N, N m] = mean of the momentum exchanged in the last two fluid steps (Ladd 1994), instead of the last step's alone. Nearly closed pores carry a trapped period-2 lattice mode that collision and bounce-back conserve; its alternating force, fed back through the grain velocities, pumped a loose bed past Mach 0.3 (measured: smoke bed at 26 deg, abort at t = 0.051 s without averaging, max Mach 0.047 to t = 0.083 s with it)."))
		((bool, buoyancy, true, , "Add the Archimedes force -rho V g to every dynamic sphere (see the class documentation)."))
		((bool, averageVelocity, true, , "Give the fluid the sphere velocities (linear and angular) averaged over the DEM steps since the last fluid step, instead of the instantaneous ones. Contact oscillations are faster than dt_LBM; their instantaneous velocities, sampled once per fluid step, act on the fluid as random kicks that pump acoustic noise into it (measured: random sphere velocities of 0.01 m/s each fluid step drive a smoke bed past Mach 0.3 in 76 steps)."))
		((int, threads, 0, Attr::noSave, "OpenMP threads of the fluid (its steps, building, checkpoint load) [-]; 0 = as many as YADE runs (``yade -j N``, default 1). YADE's own loops keep YADE's count; the per-sphere force sums are reduced in thread order, so results depend on the count at round-off level only. Not saved with the scene (a setting of the process, like ``-j``; and so that scenes saved before it existed still load): set it again after :yref:`O.load`."))
		((Real, machWarn, 0.1, , "Warn when the maximum lattice Mach number |u|/c_s exceeds this [-]."))
		((Real, machAbort, 0.3, , "Stop with an error when the maximum lattice Mach number exceeds this [-]."))
		((long, fluidSteps, 0, Attr::readonly, "Fluid steps done [-]."))
		((Real, dtLBM, 0, Attr::readonly, "Fluid time step actually used, substeps*O.dt [s]."))
		((Real, tau, 0, Attr::readonly, "Relaxation time of the fluid [-] (lattice units)."))
		((Vector3i, latticeSize, Vector3i::Zero(), Attr::readonly, "Lattice nodes nx, ny, nz [-]."))
		((Real, maxMach, 0, Attr::readonly, "Largest lattice Mach number seen so far [-]."))
		((Vector3r, totalHydroForce, Vector3r::Zero(), Attr::readonly, "Sum of the hydrodynamic forces on all spheres (fixed ones included) from the last fluid step [N]."))
		((Real, timeFluid, 0, , "Wall time spent in the fluid steps (collision, streaming, boundaries, sphere links) [s]."))
		((Real, timeCoupling, 0, , "Wall time spent gathering spheres and adding hydrodynamic forces [s]."))
		((std::string, version, IMMERSED_GIT_VERSION, Attr::readonly, "Code version (git describe) of the plugin [-]."))
		((std::vector<int>, ids_, , Attr::hidden, "Ids of the spheres of the last fluid step (saved with the scene, so that a resumed run averages as an uninterrupted one)."))
		((std::vector<Vector3r>, velSum_, , Attr::hidden, "Sum of the sphere velocities over the DEM steps since the last fluid step [m/s]."))
		((std::vector<Vector3r>, angSum_, , Attr::hidden, "Sum of the sphere angular velocities over the DEM steps since the last fluid step [rad/s]."))
		((long, nSum_, 0, Attr::hidden, "Number of DEM steps in velSum_ [-]."))
		, /* ctor */
		, /* py */
		.def("pressureField", &LBMFluidEngine::pressureField, "Excess pressure [Pa] at every node, numpy array (nx, ny, nz); 0 inside spheres.")
		.def("velocityField", &LBMFluidEngine::velocityField, "Fluid velocity [m/s] at every node, numpy array (nx, ny, nz, 3); 0 inside spheres.")
		.def("solidField", &LBMFluidEngine::solidField, "1 where a node is inside a sphere, numpy uint8 array (nx, ny, nz).")
		.def("profiles", &LBMFluidEngine::profiles, "Per lattice layer: dict of numpy arrays z [m] (layer centre, scene frame), p [Pa] (mean excess pressure over fluid nodes), ux, uy, uz [m/s] (mean over fluid nodes), solidFraction [-].")
		.def("hydroForces", &LBMFluidEngine::hydroForces, "Hydrodynamic forces of the last fluid step [N]: dict id -> numpy (3,).")
		.def("hydroTorques", &LBMFluidEngine::hydroTorques, "Hydrodynamic torques about the sphere centres of the last fluid step [N m]: dict id -> numpy (3,).")
		.def("saveFluid", &LBMFluidEngine::saveFluid, (boost::python::arg("path")), "Write the fluid state (checkpoint) to *path* (atomic).")
		.def("loadFluid", &LBMFluidEngine::loadFluid, (boost::python::arg("path")), "Read the fluid state written by saveFluid; the lattice must match the current settings.")
		.def("startupLog", &LBMFluidEngine::startupLog, "tau, lattice size, d/dx, expected Mach (builds the fluid if needed).")
		.def("build", &LBMFluidEngine::build, "Build the fluid now from the current scene and attributes (otherwise done at the first step).")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(LBMFluidEngine);

} // namespace yade
