#include "LBMFluidEngine.hpp"
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>

#include <lbm/dem_coupling.hpp>
#include <lbm/errors.hpp>
#include <lbm/fluid.hpp>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace yade {

namespace {
	// OpenMP thread count of the fluid calls: n > 0 sets it for the scope (this thread's
	// nthreads-var, which the core's parallel regions use), YADE's own count restored after.
	struct FluidThreads {
		int  saved;
		bool on;
		explicit FluidThreads(int n)
		        : saved(omp_get_max_threads())
		        , on(n > 0)
		{
			if (on) omp_set_num_threads(n);
		}
		~FluidThreads()
		{
			if (on) omp_set_num_threads(saved);
		}
	};
}

YADE_PLUGIN((LBMFluidEngine));

namespace {
	namespace py = boost::python;

	// numpy array of a flat vector with i fastest (index i + nx (j + ny k) [*ncomp + c]),
	// returned with shape (nx, ny, nz[, ncomp]).
	template <class T> py::object toNumpy(const std::vector<T>& v, int nx, int ny, int nz, int ncomp, const char* dtype)
	{
		py::object np = py::import("numpy");
		py::object bytes(py::handle<>(PyBytes_FromStringAndSize(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T))));
		py::object a = np.attr("frombuffer")(bytes, dtype);
		if (ncomp == 1) return a.attr("reshape")(py::make_tuple(nz, ny, nx)).attr("transpose")(py::make_tuple(2, 1, 0)).attr("copy")();
		return a.attr("reshape")(py::make_tuple(nz, ny, nx, ncomp)).attr("transpose")(py::make_tuple(2, 1, 0, 3)).attr("copy")();
	}
	py::object vecToNumpy(const std::vector<double>& v)
	{
		py::object np = py::import("numpy");
		py::list   l;
		for (double x : v)
			l.append(x);
		return np.attr("array")(l);
	}
	[[noreturn]] void fail(const std::string& msg) { throw std::invalid_argument("LBMFluidEngine: " + msg); }
}

void LBMFluidEngine::requireFluid(const char* what)
{
	if (!fluid) fail(std::string(what) + ": the fluid is not built yet (run a step or call build())");
}

void LBMFluidEngine::build() { buildFluid(); }

void LBMFluidEngine::buildFluid()
{
	// called from Python (build, loadFluid, startupLog) the engine may not have run yet in
	// the current scene (e.g. right after O.load): take the scene Omega holds now
	if (!scene || !scene->isPeriodic) scene = Omega::instance().getScene().get();
	if (!scene->isPeriodic) fail("the scene must be periodic (O.periodic = True): the cell gives the lattice in x and y");
	const Matrix3r& h = scene->cell->hSize;
	if (std::abs(h(0, 1)) + std::abs(h(0, 2)) + std::abs(h(1, 0)) + std::abs(h(1, 2)) + std::abs(h(2, 0)) + std::abs(h(2, 1))
	    > 1e-12 * h.norm())
		fail("the periodic cell must not be sheared or rotated (O.cell.hSize must be diagonal)");
	if (!(dx > 0)) fail("dx = " + std::to_string(double(dx)) + " must be > 0 [m]");
	if (!(zTop > zBottom)) fail("zTop = " + std::to_string(double(zTop)) + " must be > zBottom = " + std::to_string(double(zBottom)) + " [m]");
	if (!(scene->dt > 0)) fail("O.dt must be > 0 before the fluid is built");
	if (substeps < 0) fail("substeps = " + std::to_string(substeps) + " must be >= 0 (0 = derived)");
	if (threads < 0) fail("threads = " + std::to_string(threads) + " must be >= 0 (0 = YADE's count, yade -j)");
	if (substeps == 0) {
		if (!(latticeVelocity > 0)) fail("latticeVelocity = " + std::to_string(double(latticeVelocity)) + " must be > 0 [m/s]");
		substeps = lbm::dem_coupling::derived_substeps(double(dx), double(latticeVelocity), double(scene->dt));
	}
	lbm::FluidParams p;
	p.Lx    = double(h(0, 0));
	p.Ly    = double(h(1, 1));
	p.Lz    = double(zTop - zBottom);
	p.dx    = double(dx);
	p.dt    = double(substeps * scene->dt);
	p.rho   = double(rho);
	p.eta   = double(eta);
	p.magic = double(magic);
	p.interpolated_bb = interpolated;
	p.radius_shift = double(radiusShift);
	p.links_per_node = linksPerNode;
	p.average_forces = averageForces;
	p.mach_warn       = double(machWarn);
	p.mach_abort      = double(machAbort);
	try {
		p.collision = lbm::dem_coupling::collision(collision);
		lbm::dem_coupling::set_z_faces(p, bottom, top);
	} catch (const std::invalid_argument& e) {
		fail(e.what());
	}
	p.body_accel = { double(fluidAccel[0]), double(fluidAccel[1]), double(fluidAccel[2]) };
	try {
		const FluidThreads nt(threads); // first touch of the lattice by the threads that will step it
		fluid = std::make_shared<lbm::Fluid>(p);
	} catch (const std::exception& e) {
		fail(e.what());
	}
	dtLBM       = p.dt;
	tau         = fluid->tau();
	latticeSize = Vector3i(fluid->nx(), fluid->ny(), fluid->nz());
	fluidSteps  = 0;
}

void LBMFluidEngine::gatherSpheres()
{
	ids_.clear();
	for (auto* v : { &x_, &y_, &z_, &r_, &vx_, &vy_, &vz_, &wx_, &wy_, &wz_ })
		v->clear();
	fixed_.clear();
	for (const auto& b : *scene->bodies) {
		if (!b || b->isClump()) continue;
		const auto* s = dynamic_cast<const Sphere*>(b->shape.get());
		if (!s) continue;
		const State& st = *b->state;
		ids_.push_back(b->getId());
		x_.push_back(double(st.pos[0]));
		y_.push_back(double(st.pos[1]));
		z_.push_back(double(st.pos[2] - zBottom));
		r_.push_back(double(s->radius));
		vx_.push_back(double(st.vel[0]));
		vy_.push_back(double(st.vel[1]));
		vz_.push_back(double(st.vel[2]));
		wx_.push_back(double(st.angVel[0]));
		wy_.push_back(double(st.angVel[1]));
		wz_.push_back(double(st.angVel[2]));
		fixed_.push_back(b->isDynamic() ? 0 : 1);
	}
}

void LBMFluidEngine::action()
{
	using clock = std::chrono::steady_clock;
	auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
	const auto t0 = clock::now();
	if (!fluid) buildFluid();
	const long nsub = substeps;
	if (scene->iter % nsub == 0 || force_.size() == 0) {
		const std::size_t nPrev = ids_.size();
		const std::vector<int> idsPrev = ids_;
		gatherSpheres();
		const std::size_t n = ids_.size();
		if (averageVelocity && nPrev == n && idsPrev == ids_) { // the same spheres since the last fluid step
			for (std::size_t i = 0; i < n; i++) {
				double v[3] = { vx_[i], vy_[i], vz_[i] }, w[3] = { wx_[i], wy_[i], wz_[i] };
				if (!lbm::dem_coupling::mean_motion(velSum_[i].data(), angSum_[i].data(), double(nSum_), v, w)) break;
				vx_[i] = v[0];
				vy_[i] = v[1];
				vz_[i] = v[2];
				wx_[i] = w[0];
				wy_[i] = w[1];
				wz_[i] = w[2];
			}
		}
		velSum_.assign(n, Vector3r::Zero());
		angSum_.assign(n, Vector3r::Zero());
		nSum_ = 0;
		const auto t1 = clock::now();
		timeCoupling += seconds(t0, t1);
		fluid->set_spheres(n, x_.data(), y_.data(), z_.data(), r_.data(), vx_.data(), vy_.data(), vz_.data(), wx_.data(),
		                   wy_.data(), wz_.data(), fixed_.data());
		if (threads < 0) fail("threads = " + std::to_string(threads) + " must be >= 0 (0 = YADE's count, yade -j)");
		try {
			const FluidThreads nt(threads);
			fluid->step();
		} catch (const std::exception& e) {
			throw std::runtime_error(std::string("LBMFluidEngine: ") + e.what() + " (DEM iteration " + std::to_string(scene->iter) + ")");
		}
		timeFluid += seconds(t1, clock::now());
		fluidSteps++;
		maxMach = fluid->max_mach_seen();
		const auto& F = fluid->forces();
		const auto& T = fluid->torques();
		force_.resize(n);
		torque_.resize(n);
		totalHydroForce = Vector3r::Zero();
		for (std::size_t i = 0; i < n; i++) {
			force_[i]  = Vector3r(F[3 * i], F[3 * i + 1], F[3 * i + 2]);
			torque_[i] = Vector3r(T[3 * i], T[3 * i + 1], T[3 * i + 2]);
			totalHydroForce += force_[i];
		}
	}
	const auto t2 = clock::now();
	Vector3r g = Vector3r::Zero();
	if (buoyancy) {
		for (const auto& e : scene->engines)
			if (auto* ni = dynamic_cast<NewtonIntegrator*>(e.get())) g = ni->gravity;
	}
	const bool accumulate = averageVelocity && velSum_.size() == ids_.size();
	if (accumulate) nSum_++;
	for (std::size_t i = 0; i < ids_.size(); i++) {
		const auto& b = Body::byId(ids_[i], scene);
		if (!b) continue;
		if (accumulate) lbm::dem_coupling::add_motion(velSum_[i].data(), angSum_[i].data(), b->state->vel.data(), b->state->angVel.data());
		if (!b->isDynamic()) continue;
		Vector3r f = force_[i];
		if (buoyancy) {
			const auto fb = lbm::dem_coupling::buoyancy(double(rho), r_[i], g.data());
			f += Vector3r(fb[0], fb[1], fb[2]);
		}
		scene->forces.addForce(ids_[i], f);
		scene->forces.addTorque(ids_[i], torque_[i]);
	}
	timeCoupling += seconds(t2, clock::now());
}

py::object LBMFluidEngine::pressureField()
{
	requireFluid("pressureField");
	return toNumpy(fluid->pressure_field(), fluid->nx(), fluid->ny(), fluid->nz(), 1, "float64");
}
py::object LBMFluidEngine::velocityField()
{
	requireFluid("velocityField");
	return toNumpy(fluid->velocity_field(), fluid->nx(), fluid->ny(), fluid->nz(), 3, "float64");
}
py::object LBMFluidEngine::solidField()
{
	requireFluid("solidField");
	return toNumpy(fluid->solid_field(), fluid->nx(), fluid->ny(), fluid->nz(), 1, "uint8");
}
py::dict LBMFluidEngine::profiles()
{
	requireFluid("profiles");
	lbm::LayerProfiles lp = fluid->layer_profiles();
	std::vector<double> z(lp.z);
	for (double& v : z)
		v += double(zBottom);
	py::dict d;
	d["z"]             = vecToNumpy(z);
	d["p"]             = vecToNumpy(lp.pressure);
	d["ux"]            = vecToNumpy(lp.ux);
	d["uy"]            = vecToNumpy(lp.uy);
	d["uz"]            = vecToNumpy(lp.uz);
	d["solidFraction"] = vecToNumpy(lp.solid_fraction);
	return d;
}
namespace {
	py::dict perSphere(const std::vector<int>& ids, const std::vector<Vector3r>& v)
	{
		py::dict d;
		for (std::size_t i = 0; i < ids.size() && i < v.size(); i++)
			d[ids[i]] = vecToNumpy({ double(v[i][0]), double(v[i][1]), double(v[i][2]) });
		return d;
	}
}
py::object LBMFluidEngine::hydroForces() { return perSphere(ids_, force_); }
py::object LBMFluidEngine::hydroTorques() { return perSphere(ids_, torque_); }
void LBMFluidEngine::saveFluid(const std::string& path)
{
	requireFluid("saveFluid");
	fluid->save(path);
}
void LBMFluidEngine::loadFluid(const std::string& path)
{
	if (!fluid) buildFluid();
	try {
		const FluidThreads nt(threads);
		fluid->load(path);
	} catch (const std::exception& e) {
		fail(e.what());
	}
	fluidSteps = fluid->time_step_count();
	force_.clear(); // recomputed at the next step
}
std::string LBMFluidEngine::startupLog()
{
	if (!fluid) buildFluid();
	const FluidThreads nt(threads); // the log names the thread count the steps will use
	return fluid->startup_log();
}

} // namespace yade
