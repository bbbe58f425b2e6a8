/*
 * test_physics.c - every function of physics.c, against numbers worked out
 * by hand from the paper's equations (the working is in each comment), and
 * the edge cases each function documents.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "physics.h"

/* Relative-or-absolute closeness: numbers here are hand-computed to ~6 digits. */
#define assert_near(a, b, tol) assert_true(fabs((double)(a) - (double)(b)) <= (tol))

/* Table IV chain: eta_g * eta_c * fw = 0.85 * 0.90 * 0.55 = 0.42075. */
#define ETA_G 0.85
#define ETA_C 0.90
#define FW    0.55
#define M     180.0

/* Cases: km/h <-> m/s (36 km/h = 10 m/s), J <-> Wh (3600 J = 1 Wh), round trips. */
static void test_conversions(void **state)
{
    (void)state;
    assert_near(phys_kmh_to_mps(36.0), 10.0, 1e-12);
    assert_near(phys_mps_to_kmh(10.0), 36.0, 1e-12);
    assert_near(phys_J_to_Wh(3600.0), 1.0, 1e-12);
    assert_near(phys_Wh_to_J(2.0), 7200.0, 1e-9);
    assert_near(phys_mps_to_kmh(phys_kmh_to_mps(55.0)), 55.0, 1e-12);
    assert_near(phys_J_to_Wh(phys_Wh_to_J(1.299)), 1.299, 1e-12);
}

/* Cases: eq. 1 at 10 m/s: 0.5 * 180 * 100 = 9000 J; at rest 0. */
static void test_kinetic_energy(void **state)
{
    (void)state;
    assert_near(phys_kinetic_energy_J(M, 10.0), 9000.0, 1e-9);
    assert_near(phys_kinetic_energy_J(M, 0.0), 0.0, 1e-12);
}

/*
 * Cases: eq. 2, full stop from 40 km/h: v = 11.1111 m/s, 0.5*180*v^2 =
 * 11111.11 J, * 0.42075 = 4675.00 J (1.2986 Wh, Table V's 1.30); a partial
 * event 10 -> 5 m/s: 0.5*180*(100 - 25) = 6750 J * 0.42075 = 2840.06 J;
 * vf = vi -> 0; vf > vi (speeding up) -> 0; fw = 0 -> 0.
 */
static void test_recovered_energy(void **state)
{
    double v40 = 40.0 / 3.6;

    (void)state;
    assert_near(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, v40, 0.0), 4675.00, 0.01);
    assert_near(phys_J_to_Wh(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, v40, 0.0)), 1.29861, 1e-5);
    assert_near(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, 10.0, 5.0), 2840.0625, 1e-6);
    assert_true(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, v40, v40) == 0.0);
    assert_true(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, 5.0, 10.0) == 0.0);
    assert_true(phys_recovered_energy_J(ETA_G, ETA_C, 0.0, M, v40, 0.0) == 0.0);
}

/*
 * Cases: the baseline of Fig. 5 at 40 km/h: 0.80 * 0.90 * 0.45 = 0.324,
 * * 11111.11 J = 3600.0 J = 1.0 Wh; the ECBS/baseline ratio 0.42075/0.324
 * = 1.29861 ("about 30 % more"); fw = 1 leaves the rear nothing.
 */
static void test_baseline_energy(void **state)
{
    double v40 = 40.0 / 3.6;
    double base = phys_baseline_energy_J(0.80, ETA_C, FW, M, v40, 0.0);

    (void)state;
    assert_near(base, 3600.0, 1e-6);
    assert_near(phys_recovered_energy_J(ETA_G, ETA_C, FW, M, v40, 0.0) / base, 1.298611, 1e-6);
    assert_true(phys_baseline_energy_J(0.80, ETA_C, 1.0, M, v40, 0.0) == 0.0);
    assert_true(phys_baseline_energy_J(0.80, ETA_C, FW, M, v40, v40) == 0.0);
}

/* Cases: eq. 3 P = V I (72 V * 10 A = 720 W) and its inverse; V = 0 and V < 0 -> 0. */
static void test_power_current(void **state)
{
    (void)state;
    assert_near(phys_power_W(72.0, 10.0), 720.0, 1e-12);
    assert_near(phys_current_for_power_A(720.0, 72.0), 10.0, 1e-12);
    assert_near(phys_current_for_power_A(2524.5, 72.0), 35.0625, 1e-9);
    assert_true(phys_current_for_power_A(720.0, 0.0) == 0.0);
    assert_true(phys_current_for_power_A(720.0, -72.0) == 0.0);
}

/*
 * Cases: eq. 4: 30 A for one hour into 30 Ah is +1.0 (1.5 from 0.5: not
 * clamped); 15 A for 60 s into 30 Ah is 900 As / 108000 As = +0.008333;
 * discharge (negative current) lowers it; dt = 0 leaves it.
 */
static void test_soc_after(void **state)
{
    (void)state;
    assert_near(phys_soc_after(0.5, 30.0, 3600.0, 30.0), 1.5, 1e-12);
    assert_near(phys_soc_after(0.5, 15.0, 60.0, 30.0), 0.5 + 0.0083333, 1e-7);
    assert_near(phys_soc_after(0.5, -15.0, 60.0, 30.0), 0.5 - 0.0083333, 1e-7);
    assert_true(phys_soc_after(0.42, 10.0, 0.0, 30.0) == 0.42);
}

/* The equation as written, without the zero-current shortcut. */
static double soc_after_plain(double soc, double i_A, double dt_s, double capacity_Ah)
{
    return soc + i_A * dt_s / (capacity_Ah * 3600.0);
}

/* Cases: the zero-current shortcut gives the plain division's bits (the zero's sign) for every mix of
 * signed zeros, tiny and huge values, infinities and NaN in all four arguments. */
static void test_soc_after_zero_current_bits(void **state)
{
    const double v[] = { 0.0, -0.0, 0.6, -0.6, 1e-300, 5e-324, 1e300, 30.0, -30.0, INFINITY, -INFINITY, NAN };
    const size_t n = sizeof v / sizeof v[0];

    (void)state;
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++)
            for (size_t c = 0; c < n; c++)
                for (size_t d = 0; d < n; d++) {
                    double got = phys_soc_after(v[a], v[b], v[c], v[d]);
                    double want = soc_after_plain(v[a], v[b], v[c], v[d]);

                    /* Of two NaN operands an addition returns the one the compiler put first,
                     * not something the formula decides: a NaN is compared as a NaN. */
                    if (isnan(want))
                        assert_true(isnan(got));
                    else
                        assert_memory_equal(&got, &want, sizeof got);
                }
}

/* Cases: the zero shortcuts of phys_J_to_Wh() and phys_current_for_power_A() against the plain division,
 * bit for bit (the zero's sign), for the same values. */
static void test_zero_over_bits(void **state)
{
    const double v[] = { 0.0, -0.0, 0.6, -0.6, 1e-300, 5e-324, 1e300, 30.0, -30.0, INFINITY, -INFINITY, NAN };
    const size_t n = sizeof v / sizeof v[0];

    (void)state;
    for (size_t a = 0; a < n; a++) {
        double got = phys_J_to_Wh(v[a]), want = v[a] / 3600.0;

        assert_true(isnan(want) ? isnan(got) : memcmp(&got, &want, sizeof got) == 0);
        for (size_t b = 0; b < n; b++) {
            got = phys_current_for_power_A(v[a], v[b]);
            want = v[b] <= 0.0 ? 0.0 : v[a] / v[b];
            assert_true(isnan(want) ? isnan(got) : memcmp(&got, &want, sizeof got) == 0);
        }
    }
}

/* Cases: eq. 5 T = Kt I (0.5 * 35.0625 = 17.53 N*m) and its inverse; Kt = 0 and Kt < 0 -> 0. */
static void test_torque(void **state)
{
    (void)state;
    assert_near(phys_torque_Nm(0.5, 35.0625), 17.53125, 1e-12);
    assert_near(phys_current_for_torque_A(0.5, 10.0), 20.0, 1e-12);
    assert_true(phys_current_for_torque_A(0.0, 10.0) == 0.0);
    assert_true(phys_current_for_torque_A(-0.5, 10.0) == 0.0);
}

/* Cases: eq. 7 remainder 1000 - 300 = 700 N; regen above demand -> 0 (never negative); F = m a = 540 N. */
static void test_forces(void **state)
{
    (void)state;
    assert_near(phys_hydraulic_force_N(1000.0, 300.0), 700.0, 1e-12);
    assert_true(phys_hydraulic_force_N(300.0, 1000.0) == 0.0);
    assert_true(phys_hydraulic_force_N(300.0, 300.0) == 0.0);
    assert_near(phys_brake_force_N(M, 3.0), 540.0, 1e-12);
}

/*
 * Cases: eq. 8 v(2 s) from 10 m/s at 3 m/s^2 = 4 m/s; past the stop it is
 * clamped to 0; stop time 10/2 = 5 s and distance 100/4 = 25 m; a = 0 and
 * a < 0 give 0 for both (no stop).
 */
static void test_kinematics(void **state)
{
    (void)state;
    assert_near(phys_speed_at(10.0, 3.0, 2.0), 4.0, 1e-12);
    assert_true(phys_speed_at(10.0, 3.0, 5.0) == 0.0);
    assert_near(phys_speed_at(10.0, 3.0, 0.0), 10.0, 1e-12);
    assert_near(phys_stop_time_s(10.0, 2.0), 5.0, 1e-12);
    assert_near(phys_stop_distance_m(10.0, 2.0), 25.0, 1e-12);
    assert_true(phys_stop_time_s(10.0, 0.0) == 0.0);
    assert_true(phys_stop_time_s(10.0, -1.0) == 0.0);
    assert_true(phys_stop_distance_m(10.0, 0.0) == 0.0);
    assert_true(phys_stop_distance_m(10.0, -1.0) == 0.0);
}

/*
 * Cases: peak regen power at 40 km/h: 0.42075 * 180 * 3 * 11.1111 =
 * 2524.50 W (Table V's 2525); at rest 0.
 */
static void test_regen_power(void **state)
{
    (void)state;
    assert_near(phys_regen_power_W(ETA_G, ETA_C, FW, M, 3.0, 40.0 / 3.6), 2524.5, 1e-6);
    assert_true(phys_regen_power_W(ETA_G, ETA_C, FW, M, 3.0, 0.0) == 0.0);
}

/*
 * Cases: the §V-B discretisation against eq. 2 at 40 km/h (4675.00 J): the
 * rectangle rule overshoots by about P0*dt/2 (2524.5 * 0.01 / 2 = 12.6 J at
 * 10 ms), below the documented bound P0*dt; ten times finer is ten times
 * closer; a dt that does not divide the stop time (0.3 s into 3.7037 s)
 * still ends at the stop; dt <= 0 and a <= 0 -> 0.
 */
static void test_discrete_converges(void **state)
{
    double v0 = 40.0 / 3.6;
    double exact = phys_recovered_energy_J(ETA_G, ETA_C, FW, M, v0, 0.0);
    double p0 = 2524.5;
    double prev_err = INFINITY;

    (void)state;
    for (double dt = 0.1; dt > 1e-5; dt /= 10.0) {
        double e = phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 3.0, v0, dt);
        double err = fabs(e - exact);

        assert_true(err <= p0 * dt);
        assert_true(err < prev_err / 5.0);
        prev_err = err;
    }
    assert_near(phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 3.0, v0, 0.01) - exact, 12.6225, 0.1);
    assert_true(fabs(phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 3.0, v0, 0.3) - exact) <= p0 * 0.3);
    assert_true(phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 3.0, v0, 0.0) == 0.0);
    assert_true(phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 3.0, v0, -0.1) == 0.0);
    assert_true(phys_stop_energy_discrete_J(ETA_G, ETA_C, FW, M, 0.0, v0, 0.01) == 0.0);
}

/*
 * Cases: eq. 9: 40 * 0.7305 Wh = 29.22 Wh; 0 events -> 0. eq. 10:
 * 29.2 / 25 = 1.168 km; e_avg <= 0 -> 0. SOC share: 21.6 Wh of 72 V * 30 Ah
 * (2160 Wh) = 1.0 %; zero capacity -> 0.
 */
static void test_cycle_range_soc(void **state)
{
    (void)state;
    assert_near(phys_cycle_energy(40, 0.7305), 29.22, 1e-12);
    assert_true(phys_cycle_energy(0, 0.7305) == 0.0);
    assert_near(phys_range_gain_km(29.2, 25.0), 1.168, 1e-12);
    assert_true(phys_range_gain_km(29.2, 0.0) == 0.0);
    assert_true(phys_range_gain_km(29.2, -25.0) == 0.0);
    assert_near(phys_soc_gain_pct(21.6, 72.0, 30.0), 1.0, 1e-12);
    assert_true(phys_soc_gain_pct(21.6, 0.0, 30.0) == 0.0);
    assert_true(phys_soc_gain_pct(21.6, 72.0, 0.0) == 0.0);
}

/*
 * Cases: eq. 11 with Table IV: 0.50 + 0.52 * 3.0 / (1.35 * 9.80665) =
 * 0.50 + 1.56 / 13.238978 = 0.617834; a = 0 -> static 0.5; above 1 not
 * clamped (10 m/s^2 on a 0.9 m high CG: 0.5 + 9/13.238978 = 1.17981).
 * §VI-E ratio 0.55 / 0.617834 = 0.890207; load <= 0 -> 0.
 */
static void test_weight_transfer(void **state)
{
    (void)state;
    assert_near(phys_front_load_fraction(0.50, 0.52, 1.35, 3.0), 0.617834, 1e-6);
    assert_near(phys_front_load_fraction(0.50, 0.52, 1.35, 0.0), 0.5, 1e-12);
    assert_near(phys_front_load_fraction(0.50, 0.90, 1.35, 10.0), 1.179811, 1e-6);
    assert_near(phys_allocation_ratio(0.55, 0.617834), 0.890207, 1e-6);
    assert_true(phys_allocation_ratio(0.55, 0.0) == 0.0);
    assert_true(phys_allocation_ratio(0.55, -1.0) == 0.0);
}

/* Cases: wheel torque 100 N * 0.3 m = 30 N*m and back; r = 0 -> 0. */
static void test_wheel(void **state)
{
    (void)state;
    assert_near(phys_wheel_torque_Nm(100.0, 0.3), 30.0, 1e-12);
    assert_near(phys_wheel_force_N(30.0, 0.3), 100.0, 1e-9);
    assert_true(phys_wheel_force_N(30.0, 0.0) == 0.0);
}

/*
 * Machine losses. A machine of kt 1.0 N*m/A, R 0.04 ohm, k1 0.6, k2 0.008 at
 * w = 25 rad/s carrying 50 N*m: I = 50 A, copper 2500 * 0.04 = 100 W, speed
 * terms 0.6 * 25 + 0.008 * 625 = 15 + 5 = 20 W, loss 120 W; regen
 * 50 * 25 - 120 = 1130 W, drive 1250 + 120 = 1370 W; no torque, no loss.
 * Best regen torque w kt^2 / (2 R) = 25 / 0.08 = 312.5 N*m (capped at 200);
 * without resistance the cap. The torque for 500 W: 0.04 T^2 - 25 T + 520 = 0,
 * lower root (25 - sqrt(625 - 83.2)) / 0.08 = 21.485 N*m, which gives back
 * 500 W; a power above the best point's gives the best torque.
 */
static void test_machine(void **state)
{
    (void)state;
    phys_machine_t m = {
        .kt_Nm_per_A = 1.0, .r_ohm = 0.04, .k1_W_s_per_rad = 0.6, .k2_W_s2_per_rad2 = 0.008
    };

    assert_near(phys_machine_loss_W(&m, 50.0, 25.0), 120.0, 1e-9);
    assert_near(phys_machine_loss_W(&m, -50.0, 25.0), 120.0, 1e-9);
    assert_true(phys_machine_loss_W(&m, 0.0, 25.0) == 0.0);
    assert_near(phys_machine_regen_W(&m, 50.0, 25.0), 1130.0, 1e-9);
    assert_near(phys_machine_drive_W(&m, 50.0, 25.0), 1370.0, 1e-9);
    assert_near(phys_machine_best_regen_torque_Nm(&m, 25.0, 400.0), 312.5, 1e-9);
    assert_near(phys_machine_best_regen_torque_Nm(&m, 25.0, 200.0), 200.0, 1e-12);
    assert_true(phys_machine_best_regen_torque_Nm(&m, 25.0, 0.0) == 0.0);
    double t = phys_machine_torque_for_regen_W(&m, 500.0, 25.0, 200.0);

    assert_near(t, (25.0 - sqrt(625.0 - 83.2)) / 0.08, 1e-9);
    assert_near(phys_machine_regen_W(&m, t, 25.0), 500.0, 1e-6);
    assert_near(phys_machine_torque_for_regen_W(&m, 1e6, 25.0, 200.0), 200.0, 1e-12);
    assert_true(phys_machine_torque_for_regen_W(&m, 0.0, 25.0, 200.0) == 0.0);

    phys_machine_t ideal = { .kt_Nm_per_A = 1.0 };

    assert_near(phys_machine_best_regen_torque_Nm(&ideal, 25.0, 150.0), 150.0, 1e-12);
    assert_near(phys_machine_torque_for_regen_W(&ideal, 500.0, 25.0, 150.0), 20.0, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conversions),
        cmocka_unit_test(test_soc_after_zero_current_bits),
        cmocka_unit_test(test_zero_over_bits),
        cmocka_unit_test(test_kinetic_energy),
        cmocka_unit_test(test_recovered_energy),
        cmocka_unit_test(test_baseline_energy),
        cmocka_unit_test(test_power_current),
        cmocka_unit_test(test_soc_after),
        cmocka_unit_test(test_torque),
        cmocka_unit_test(test_forces),
        cmocka_unit_test(test_kinematics),
        cmocka_unit_test(test_regen_power),
        cmocka_unit_test(test_discrete_converges),
        cmocka_unit_test(test_cycle_range_soc),
        cmocka_unit_test(test_weight_transfer),
        cmocka_unit_test(test_wheel),
        cmocka_unit_test(test_machine),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
