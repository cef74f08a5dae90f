#include "l1andi/airframe/trim.hpp"
#include "l1andi/airframe/rcam.hpp"
#include "l1andi/airframe/linearise.hpp"
#include <numbers>
#include <cstdio>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
namespace l1andi::airframe {
constexpr double kDeg = std::numbers::pi/180;
RcamModel mk(MomentTransfer t){RcamOptions o; o.transfer=t; return RcamModel(o);}
void show(const char* tag, const TrimResult& r){
  std::printf("%s: %s it=%d res=%.3e t=%.4f bl='%s' msg='%s'\n  z(deg)=", tag, to_string(r.status), r.iterations, r.residual_norm, r.time_s, r.binding_limit.c_str(), r.message.c_str());
  for(int i=0;i<7;++i) std::printf("%.7f ", r.unknowns(i)/kDeg);
  std::printf("dth=%.9f  u=%.6f w=%.6f dT=%.8f rad\n", r.unknowns(7), r.point.x(0), r.point.x(2), r.unknowns(5));
}
TEST(Scratch, All){
  const TrimLimits lim = TrimLimits::from(paper_actuators(2), 18*kDeg);
  for (auto t : {MomentTransfer::public_form, MomentTransfer::consistent}) {
    RcamModel m = mk(t);
    TrimRequest rq; rq.airspeed_m_s=85; rq.altitude_m=0; rq.mass=m.nominal_mass_properties();
    show("85/0", trim(m,rq,lim));
    rq.airspeed_m_s=80; rq.altitude_m=500;
    show("80/500 N", trim(m,rq,lim));
    show("80/500 I", trim(m,rq,lim,TrimSolver::ipopt));
    rq.mass.cg_offset_m = Vec3(0.2,0.3,0.25);
    show("cg N", trim(m,rq,lim));
    show("cg I", trim(m,rq,lim,TrimSolver::ipopt));
    rq.closing = TrimClosing::zero_sideslip;
    show("cg zs N", trim(m,rq,lim));
    rq.closing = TrimClosing::wings_level;
    for (double X : {0.15,0.23,0.31,0.39}) {
      rq.mass.cg_offset_m = Vec3(-(X-0.23)*6.6,0,0);
      show("sweep phys", trim(m,rq,lim));
      rq.mass.cg_offset_m = Vec3((X-0.23)*6.6,0,0);
      show("sweep mirror", trim(m,rq,lim));
    }
    rq.mass.cg_offset_m.setZero();
    rq.flight_path_rad = 3*kDeg;
    show("climb", trim(m,rq,lim));
    rq.flight_path_rad = 0;
    rq.airspeed_m_s=40;
    show("40 N", trim(m,rq,lim));
    show("40 I", trim(m,rq,lim,TrimSolver::ipopt));
    rq.airspeed_m_s=80;
    rq.mass.cg_offset_m = Vec3(0,3,0);
    show("dy3 N", trim(m,rq,lim));
    show("dy3 I", trim(m,rq,lim,TrimSolver::ipopt));
    rq.mass.cg_offset_m = Vec3(0,0.3,0);
    show("dy.3 N", trim(m,rq,lim));
  }
}
}
