// m113_diag: shared/reference/chrono-m113/m113_ref.cpp (the program that made the reference runs,
// same arguments, same CSV, bit for bit) with a second file, NAME_diag.csv, of what each part of
// the running gear puts on the chassis: per road wheel its centre's height in the chassis frame
// (zrel, xrel) and in the world (zw), the force of its arm on the chassis (fx, fz, world axes) and
// of its shoes on the wheel (fc); per track the sprocket's and the idler's force on the chassis and
// the tensioner's force (ten); and the chassis's own m·(a − g). See README.md beside it.
//
// M113 reference-data generator (Project Chrono, Chrono::Vehicle M113 model).
// Straight-line constant-speed runs on rigid terrain, no visualisation.
//
// Usage:
//   m113_ref --case NAME --speed KMH --tend SEC --out FILE.csv
//            [--terrain flat|halfround|mesh] [--mesh FILE.obj]
//            [--obst_x 22] [--obst_r 0.2] [--obst_w 4]
//            [--xstop X] [--log_x0 X0] [--log_x1 X1]
//
// Vehicle: chrono::vehicle::m113::M113, single-pin shoes, BDS driveline, shaft brakes,
// SIMPLE_MAP engine + AUTOMATIC_SIMPLE_MAP transmission (as in demo_VEH_M113), SMC contact,
// Bullet collision, BARZILAIBORWEIN solver + EULER_IMPLICIT_LINEARIZED, step 5e-4 s.
// Driver: ChPathFollowerDriver on a straight line, PID speed controller (Kp=0.6, Ki=0.3, Kd=0 as in demo).
//
// Output CSV (1 kHz): see header line. Specific force f = R^T (a - g) at the driver point
// (chassis reference frame axes: x fwd, y left, z up).  At rest on level ground f_z = +9.81.
// Angles: ZYX Tait-Bryan angles of the chassis reference frame: yaw about world z, pitch about
// chassis y (left; positive = nose DOWN), roll about chassis x (positive = left side up... i.e.
// right-handed about x fwd).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>

#include "chrono/physics/ChBody.h"
#include "chrono/physics/ChSystemSMC.h"
#include "chrono/collision/ChCollisionShapeCylinder.h"
#include "chrono/solver/ChIterativeSolverVI.h"
#include "chrono/utils/ChFilters.h"

#include "chrono_vehicle/ChVehicleDataPath.h"
#include "chrono_vehicle/driver/ChPathFollowerDriver.h"
#include "chrono_vehicle/terrain/RigidTerrain.h"
#include "chrono_vehicle/utils/ChVehiclePath.h"

#include "chrono_models/vehicle/m113/M113.h"
#include "chrono_vehicle/tracked_vehicle/idler/ChTranslationalIdler.h"

using namespace chrono;
using namespace chrono::vehicle;
using namespace chrono::vehicle::m113;

int main(int argc, char* argv[]) {
    std::map<std::string, std::string> opt;
    for (int i = 1; i + 1 < argc; i += 2)
        opt[std::string(argv[i]).substr(2)] = argv[i + 1];
    auto get = [&](const std::string& k, const std::string& d) { return opt.count(k) ? opt[k] : d; };

    std::string case_name = get("case", "flat_10");
    double speed_kmh = std::stod(get("speed", "10"));
    double t_end = std::stod(get("tend", "15"));
    std::string out_file = get("out", case_name + ".csv");
    std::string terrain_type = get("terrain", "flat");
    std::string mesh_file = get("mesh", "");
    double obst_x = std::stod(get("obst_x", "22"));
    double obst_r = std::stod(get("obst_r", "0.2"));
    double obst_w = std::stod(get("obst_w", "4"));
    double x_stop = std::stod(get("xstop", "1e9"));
    double log_x0 = std::stod(get("log_x0", "1e9"));
    double log_x1 = std::stod(get("log_x1", "1e9"));
    bool mesh_connected = std::stoi(get("mesh_connected", "0")) != 0;
    double mesh_radius = std::stod(get("mesh_radius", "0"));
    double steer_L = std::stod(get("steer_L", "10"));
    double steer_kp = std::stod(get("steer_kp", "0.2"));
    double steer_ki = std::stod(get("steer_ki", "0"));
    double steer_kd = std::stod(get("steer_kd", "0"));
    double spd_kp = std::stod(get("spd_kp", "0.6"));
    double spd_ki = std::stod(get("spd_ki", "0.3"));
    bool spd_reset = std::stoi(get("spd_reset", "1")) != 0;
    double target_speed = speed_kmh / 3.6;

    const double step_size = 5e-4;
    const int out_every = 2;  // 1 kHz output
    const double g = 9.81;

    // ---------------- vehicle (as demo_VEH_M113) ----------------
    ChContactMethod contact_method = ChContactMethod::SMC;
    M113 m113;
    m113.SetContactMethod(contact_method);
    m113.SetCollisionSystemType(ChCollisionSystem::Type::BULLET);
    m113.SetTrackShoeType(TrackShoeType::SINGLE_PIN);
    m113.SetDoublePinTrackShoeType(DoublePinTrackShoeType::ONE_CONNECTOR);
    m113.SetTrackBushings(false);
    m113.SetSuspensionBushings(false);
    m113.SetTrackStiffness(false);
    m113.SetDrivelineType(DrivelineTypeTV::BDS);
    m113.SetBrakeType(BrakeType::SHAFTS);
    m113.SetEngineType(EngineModelType::SIMPLE_MAP);
    m113.SetTransmissionType(TransmissionModelType::AUTOMATIC_SIMPLE_MAP);
    m113.SetChassisCollisionType(CollisionType::NONE);
    m113.SetChassisFixed(false);
    m113.CreateTrack(true);

    ChVector3d initLoc(0, 0, 0.8);  // chassis reference frame (sprocket axis level); s = x - 0
    m113.SetInitPosition(ChCoordsys<>(initLoc, QUNIT));
    m113.Initialize();
    auto& vehicle = m113.GetVehicle();
    m113.SetChassisVisualizationType(VisualizationType::NONE);
    m113.SetSprocketVisualizationType(VisualizationType::NONE);
    m113.SetIdlerVisualizationType(VisualizationType::NONE);
    m113.SetSuspensionVisualizationType(VisualizationType::NONE);
    m113.SetIdlerWheelVisualizationType(VisualizationType::NONE);
    m113.SetRoadWheelVisualizationType(VisualizationType::NONE);
    m113.SetTrackShoeVisualizationType(VisualizationType::NONE);

    ChSystem* sys = m113.GetSystem();
    sys->SetGravitationalAcceleration(ChVector3d(0, 0, -g));
    sys->SetNumThreads(1, 1, 1);

    // ---------------- terrain ----------------
    RigidTerrain terrain(sys);
    ChContactMaterialData minfo;
    minfo.mu = 0.9f;
    minfo.cr = 0.2f;
    minfo.Y = 2e7f;
    auto patch_mat = minfo.CreateMaterial(contact_method);
    if (terrain_type == "mesh") {
        terrain.AddPatch(patch_mat, CSYSNORM, mesh_file, mesh_connected, mesh_radius, false);
    } else {
        // box patch, top surface at z=0, x in [-30, 270]
        terrain.AddPatch(patch_mat, ChCoordsys<>(ChVector3d(120, 0, 0), QUNIT), 300.0, 20.0, 1.0);
    }
    terrain.Initialize();

    if (terrain_type == "halfround") {
        // rigid cylinder, axis along y at ground level (z=0), x = obst_x
        auto obstacle = chrono_types::make_shared<ChBody>();
        obstacle->SetPos(ChVector3d(obst_x, 0, 0));
        obstacle->SetFixed(true);
        obstacle->EnableCollision(true);
        auto obst_mat = minfo.CreateMaterial(contact_method);
        auto ct_shape = chrono_types::make_shared<ChCollisionShapeCylinder>(obst_mat, obst_r, obst_w);
        obstacle->AddCollisionShape(ct_shape, ChFrame<>(VNULL, QuatFromAngleX(CH_PI_2)));
        sys->AddBody(obstacle);
    }

    // ---------------- driver ----------------
    auto path = StraightLinePath(ChVector3d(-10, 0, 0.5), ChVector3d(400, 0, 0.5), 50);
    auto driver = std::make_shared<ChPathFollowerDriver>(vehicle, path, "straight", target_speed);
    driver->GetSteeringController().SetLookAheadDistance(steer_L);
    driver->GetSteeringController().SetGains(steer_kp, steer_ki, steer_kd);
    driver->GetSpeedController().SetGains(spd_kp, spd_ki, 0);
    bool spd_was_reset = false;
    double t_spd_reset = -1;
    driver->Initialize();

    // ---------------- solver (as demo_VEH_M113 / SetChronoSolver) ----------------
    sys->SetSolverType(ChSolver::Type::BARZILAIBORWEIN);
    {
        auto solver = std::static_pointer_cast<ChIterativeSolverVI>(sys->GetSolver());
        solver->SetMaxIterations(100);
        solver->SetOmega(0.8);
        solver->SetSharpnessLambda(1.0);
    }
    sys->SetTimestepperType(ChTimestepper::Type::EULER_IMPLICIT_LINEARIZED);

    // ---------------- ISO 2631 logger ----------------
    chrono::utils::ChISO2631_Vibration_SeatCushionLogger seat_logger(out_every * step_size);
    bool logging = false;
    double log_t0 = -1, log_t1 = -1;

    // ---------------- output ----------------
    std::ofstream csv(out_file);
    csv << "t,x_com,y_com,z_com,roll_rad,pitch_rad,yaw_rad,fx_drv,fy_drv,fz_drv,speed,x_ref,throttle,braking\n";
    csv << std::setprecision(9);
    std::ofstream dg(out_file.substr(0, out_file.size() - 4) + "_diag.csv");
    dg << std::setprecision(9);
    dg << "t,x_ref,chassis_fx,chassis_fz";
    for (int side = 0; side < 2; side++) {
        const char* sn = side == 0 ? "L" : "R";
        for (int i = 0; i < 5; i++)
            dg << ",w" << sn << i + 1 << "_zrel,w" << sn << i + 1 << "_fx,w" << sn << i + 1 << "_fz,w" << sn << i + 1 << "_xrel,w" << sn << i + 1 << "_zw,w" << sn << i + 1 << "_fc";
        dg << ",spr" << sn << "_fx,spr" << sn << "_fz,idl" << sn << "_fx,idl" << sn << "_fz,ten" << sn;
    }
    dg << "\n";

    ChVector3d drv_loc = vehicle.GetChassis()->GetLocalDriverCoordsys().pos;
    std::cout << "case " << case_name << " target " << target_speed << " m/s, driver point (chassis frame) " << drv_loc
              << ", vehicle mass " << vehicle.GetMass() << " kg, shoes/side " << vehicle.GetNumTrackShoes(LEFT)
              << ", shoe pitch " << vehicle.GetTrackShoe(LEFT, 0)->GetPitch() << std::endl;

    auto wall0 = std::chrono::steady_clock::now();
    std::clock_t cpu0 = std::clock();
    int step = 0;
    double time = 0;
    bool chassis_contact_reported = false;
    while (true) {
        time = sys->GetChTime();
        if (time >= t_end - 1e-9 || vehicle.GetPos().x() >= x_stop)
            break;

        // anti-windup: zero the speed-PID integral the first time the target speed is reached
        if (spd_reset && !spd_was_reset && vehicle.GetSpeed() >= target_speed) {
            driver->GetSpeedController().Reset(vehicle.GetRefFrame());
            spd_was_reset = true;
            t_spd_reset = time;
            std::cout << "speed controller reset at t=" << time << std::endl;
        }
        DriverInputs inputs = driver->GetInputs();
        driver->Synchronize(time);
        terrain.Synchronize(time);
        m113.Synchronize(time, inputs);
        driver->Advance(step_size);
        terrain.Advance(step_size);
        m113.Advance(step_size);
        step++;

        if (step % out_every == 0) {
            double t = sys->GetChTime();
            auto chassis_body = m113.GetChassisBody();
            ChVector3d com = chassis_body->GetPos();
            const ChFrameMoving<>& ref = chassis_body->GetFrameRefToAbs();
            ChMatrix33<> R = ref.GetRotMat();
            double roll = std::atan2(R(2, 1), R(2, 2));
            double pitch = std::asin(-std::max(-1.0, std::min(1.0, R(2, 0))));
            double yaw = std::atan2(R(1, 0), R(0, 0));
            ChVector3d acc_loc = vehicle.GetPointAcceleration(drv_loc);  // R^T a_abs
            ChVector3d g_loc = ref.TransformDirectionParentToLocal(ChVector3d(0, 0, -g));
            ChVector3d f = acc_loc - g_loc;  // specific force, chassis axes
            double v = vehicle.GetSpeed();
            double xref = vehicle.GetPos().x();
            csv << t << "," << com.x() << "," << com.y() << "," << com.z() << "," << roll << "," << pitch << "," << yaw
                << "," << f.x() << "," << f.y() << "," << f.z() << "," << v << "," << xref << "," << inputs.m_throttle
                << "," << inputs.m_braking << "\n";

            {
                auto ch = m113.GetChassisBody();
                ChVector3d gv(0, 0, -g);
                ChVector3d fch = (ch->GetPosDt2() - gv) * ch->GetMass();
                dg << t << "," << xref << "," << fch.x() << "," << fch.z();
                ChFrameMoving<> cref = ch->GetFrameRefToAbs();
                auto link_force_on_body1 = [](const std::shared_ptr<ChLinkLockRevolute>& l) {
                    return l->GetFrame1Abs().TransformDirectionLocalToParent(l->GetReaction1().force);
                };
                // force on the chassis from a carrier body: minus what the chassis puts on the carrier
                auto from_carrier = [&](const std::shared_ptr<ChBody>& carrier, const std::shared_ptr<ChLinkLockRevolute>& wheel_rev) {
                    ChVector3d on_carrier_from_wheel = link_force_on_body1(wheel_rev);
                    ChVector3d on_carrier_from_chassis = (carrier->GetPosDt2() - gv) * carrier->GetMass() - on_carrier_from_wheel;
                    return -on_carrier_from_chassis;
                };
                for (int side = 0; side < 2; side++) {
                    auto track = vehicle.GetTrackAssembly(side == 0 ? LEFT : RIGHT);
                    for (int i = 0; i < 5; i++) {
                        auto susp = track->GetTrackSuspension(i);
                        ChVector3d wp = cref.TransformPointParentToLocal(susp->GetRoadWheel()->GetBody()->GetPos());
                        ChVector3d f = from_carrier(susp->GetCarrierBody(), susp->GetWheelRevolute());
                        auto wb = susp->GetRoadWheel()->GetBody();
                        // what the shoes put on the wheel: all but the arm's force and gravity
                        ChVector3d on_wheel_from_arm = -link_force_on_body1(susp->GetWheelRevolute());
                        ChVector3d fc = (wb->GetPosDt2() - gv) * wb->GetMass() - on_wheel_from_arm;
                        dg << "," << wp.z() << "," << f.x() << "," << f.z() << "," << wp.x() << "," << wb->GetPos().z() << "," << fc.z();
                    }
                    // sprocket: revolute body1 = chassis
                    ChVector3d fs = link_force_on_body1(track->GetSprocket()->GetRevolute());
                    auto idler = track->GetIdler();
                    ChVector3d fi = from_carrier(idler->GetCarrierBody(), idler->GetIdlerWheel()->GetRevolute());
                    double ten = 0;
                    if (auto ti = std::dynamic_pointer_cast<ChTranslationalIdler>(idler)) ten = ti->GetTensioner()->GetForce();
                    dg << "," << fs.x() << "," << fs.z() << "," << fi.x() << "," << fi.z() << "," << ten;
                }
                dg << "\n";
            }
            if (xref >= log_x0 && xref < log_x1) {
                if (!logging) {
                    logging = true;
                    log_t0 = t;
                }
                // vertical channel: specific force minus g (zero-mean on level ground)
                seat_logger.AddData(v, f.x(), f.y(), f.z() - g);
                log_t1 = t;
            }
        }
        if (!chassis_contact_reported && vehicle.IsPartInContact(TrackedCollisionFlag::CHASSIS)) {
            std::cout << time << " chassis contact" << std::endl;
            chassis_contact_reported = true;
        }
        if (step % 2000 == 0) {
            std::cout << "t=" << sys->GetChTime() << " x=" << vehicle.GetPos().x() << " v=" << vehicle.GetSpeed()
                      << " z=" << vehicle.GetPos().z() << " y=" << vehicle.GetPos().y()
                      << " yaw=" << vehicle.GetRot().GetCardanAnglesZYX().z() << " | step " << sys->GetTimerStep() << " coll "
                      << sys->GetTimerCollision() << " ls " << sys->GetTimerLSsolve() << " upd "
                      << sys->GetTimerUpdate() << std::endl;
        }
    }
    auto wall1 = std::chrono::steady_clock::now();
    double wall = std::chrono::duration<double>(wall1 - wall0).count();
    double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    double tsim = sys->GetChTime();
    csv.close();

    std::ofstream js(out_file.substr(0, out_file.size() - 4) + "_run.json");
    js << std::setprecision(9);
    js << "{\n  \"case\": \"" << case_name << "\",\n  \"target_speed_mps\": " << target_speed
       << ",\n  \"sim_time_s\": " << tsim << ",\n  \"wall_time_loop_s\": " << wall
       << ",\n  \"cpu_time_loop_s\": " << cpu << ",\n  \"rtf_wall_over_sim\": " << wall / tsim << ",\n  \"rtf_cpu_over_sim\": " << cpu / tsim << ",\n  \"final_x_ref\": " << vehicle.GetPos().x()
       << ",\n  \"vehicle_mass_kg\": " << vehicle.GetMass()
       << ",\n  \"shoe_pitch_m\": " << vehicle.GetTrackShoe(LEFT, 0)->GetPitch()
       << ",\n  \"shoes_per_side\": " << vehicle.GetNumTrackShoes(LEFT)
       << ",\n  \"steering_pid\": {\"lookahead_m\": " << steer_L << ", \"kp\": " << steer_kp << ", \"ki\": " << steer_ki << ", \"kd\": " << steer_kd << "}"
       << ",\n  \"speed_pid\": {\"kp\": " << spd_kp << ", \"ki\": " << spd_ki << ", \"kd\": 0, \"integral_reset_at_first_target_crossing_t\": " << t_spd_reset << "}"
       << ",\n  \"driver_point_chassis_frame\": [" << drv_loc.x() << ", " << drv_loc.y() << ", " << drv_loc.z() << "]";
    if (logging) {
        js << ",\n  \"iso2631_chrono\": {\"t0\": " << log_t0 << ", \"t1\": " << log_t1
           << ", \"exposure_s\": " << seat_logger.GetExposureTime() << ", \"aw_z\": " << seat_logger.GetAW_Z()
           << ", \"aw_x\": " << seat_logger.GetAW_X() << ", \"aw_y\": " << seat_logger.GetAW_Y()
           << ", \"aw_v\": " << seat_logger.GetAW_V() << ", \"vdv\": " << seat_logger.GetVDV()
           << ", \"input_rms_z\": " << seat_logger.GetInputRMS_Z() << ", \"avg_speed\": " << seat_logger.GetAVGSpeed()
           << ", \"absorbed_power_vertical_W\": " << seat_logger.GetAbsorbedPowerVertical() << "}";
    }
    js << "\n}\n";
    js.close();
    std::cout << "done: sim " << tsim << " s, wall " << wall << " s, cpu " << cpu << " s, RTF " << wall / tsim << std::endl;
    return 0;
}
