// The paper's closed loop through the native C API from C++: plant and AFTC controller behind
// RAII handles, errors as exceptions. Same loop and output as examples/c/closed_loop.c: sample at
// t_k = k T (T = 1 ms), step the plant from t_k over T with the force held, advance the
// controller; 60 s; prints the tracking RMSE and the bound summary as `key = value` lines.
//
// Build (from the repository root, after `cargo build --release`):
//   c++ -std=c++17 -O2 -Iinclude examples/cpp/closed_loop.cpp -Ltarget/release -lcrf
//       -Wl,-rpath,"$PWD/target/release" -o closed_loop_cpp      (one line)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "crf.h"

namespace {

void check(CrfStatus status, const char *what) {
    if (status != CRF_OK) {
        throw std::runtime_error(std::string(what) + " failed: " + crf_status_name(status) + ": " +
                                 crf_last_error());
    }
}

struct PlantDeleter {
    void operator()(CrfPlant *p) const noexcept { crf_plant_free(p); }
};
struct ControllerDeleter {
    void operator()(CrfController *c) const noexcept { crf_controller_free(c); }
};
using Plant = std::unique_ptr<CrfPlant, PlantDeleter>;
using Controller = std::unique_ptr<CrfController, ControllerDeleter>;

Plant make_plant(const CrfPlantParams &params) {
    CrfPlant *raw = nullptr;
    check(crf_plant_create(&params, &raw), "crf_plant_create");
    return Plant(raw);
}

Controller make_controller(const CrfControllerParams &params) {
    CrfController *raw = nullptr;
    check(crf_controller_create(&params, &raw), "crf_controller_create");
    return Controller(raw);
}

// The clock of crf::sim::Scenario::steps (and of an FMU): steps of exactly T, time advancing
// as t + h, a last partial step if T does not divide t_end (a remainder below 1e-6 T is rounding).
struct Schedule {
    double period, t_end;
    long full;
    Schedule(double T, double end)
        : period(T), t_end(end), full(static_cast<long>(std::floor((end / T) * (1.0 + 1e-12)))) {}
    // The step after sample k at time t, or 0 after the last sample.
    double step(long k, double t) const {
        const double h = k < full ? period : t_end - t;
        return k < full || h > 1e-6 * period ? h : 0.0;
    }
};

}  // namespace

int main(int argc, char **argv) try {
    const Schedule schedule(1e-3, argc > 1 ? std::atof(argv[1]) : 60.0);
    if (crf_api_version() != CRF_API_VERSION) {
        throw std::runtime_error("crf.h and libcrf are different API versions");
    }

    CrfPlantParams plant_params;
    CrfControllerParams controller_params;
    check(crf_plant_default_params(&plant_params), "crf_plant_default_params");
    check(crf_controller_default_params(&controller_params), "crf_controller_default_params");
    controller_params.algorithm = CRF_ALGORITHM_AFTC;
    const Plant plant = make_plant(plant_params);
    const Controller controller = make_controller(controller_params);

    std::array<double, 2> sum_sq{}, max_mu{}, peak_u{};
    unsigned long samples = 0, outside = 0;
    CrfPlantState x{};
    CrfDiagnostics d{};
    std::array<double, 2> u{};
    double t = 0.0;
    for (long k = 0;; ++k) {
        check(crf_plant_state(plant.get(), &x), "crf_plant_state");
        check(crf_controller_sample(controller.get(), t, x.q, x.q_dot, u.data(), &d),
              "crf_controller_sample");
        ++samples;
        outside += d.bound_ok ? 0 : 1;
        for (std::size_t i = 0; i < 2; ++i) {
            sum_sq[i] += d.e1[i] * d.e1[i];
            max_mu[i] = std::max(max_mu[i], d.mu[i]);
            peak_u[i] = std::max(peak_u[i], std::fabs(u[i]));
        }
        const double h = schedule.step(k, t);
        if (h == 0.0) {
            break;
        }
        check(crf_plant_step(plant.get(), t, h, u.data(), nullptr), "crf_plant_step");
        check(crf_controller_advance(controller.get(), h), "crf_controller_advance");
        t += h;
    }

    const double n = static_cast<double>(samples);
    std::printf("library = %s\n", crf_version());
    std::printf("algorithm = aftc\n");
    std::printf("samples = %lu\n", samples);
    std::printf("rmse_theta = %.17g\n", std::sqrt(sum_sq[0] / n));
    std::printf("rmse_phi = %.17g\n", std::sqrt(sum_sq[1] / n));
    std::printf("samples_outside_bounds = %lu\n", outside);
    std::printf("max_mu_theta = %.17g\n", max_mu[0]);
    std::printf("max_mu_phi = %.17g\n", max_mu[1]);
    std::printf("peak_u_f_theta = %.17g\n", peak_u[0]);
    std::printf("peak_u_f_phi = %.17g\n", peak_u[1]);
    return EXIT_SUCCESS;
} catch (const std::exception &e) {
    std::fprintf(stderr, "%s\n", e.what());
    return EXIT_FAILURE;
}
