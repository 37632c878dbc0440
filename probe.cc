#include <cstdio>
#include <cstdlib>
#include <cmath>
#include "aquaservo/plant_sim/identify_fit.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/linearise.h"
using namespace aquaservo;
void run(const char* name, plant_sim::CylinderParams c, float a, float b, unsigned bit, unsigned dur, double noise){
  plant_sim::IdentRunSpec spec; spec.plant=plant_sim::PlantKind::kNonlinear; spec.cylinder_given=true; spec.cylinder=c;
  spec.converters.noise_std_m=noise; spec.converters.seed=1;
  spec.ident.amplitude_v=a; spec.ident.bias_v=b; spec.ident.bit_ticks=bit; spec.ident.duration_ticks=dur;
  ident::IdentState st{}; auto t=plant_sim::run_identification(spec,&st);
  std::vector<double> y,u; double vmin=1e9,vmax=-1e9; int rev=0; double prev=0;
  for(auto&r:t.rows){y.push_back(r.y_m);u.push_back(r.u_v); double v=r.x[1]; if(prev*v<0) rev++; prev=v;}
  auto f=plant_sim::identify(y,u,1e-3);
  auto lin=plant_sim::linearise_mid_stroke(c).plant;
  std::printf("%-12s a=%.2f b=%.2f bit=%u dur=%u: Kqa %+.1f%% wn %+.1f%% d %+.1f%% rms %.2g off %.3f rev %d st %d\n",name,a,b,bit,dur,
   100*(f.plant.kqa_mps_per_v/lin.kqa_mps_per_v-1),100*(f.plant.wn_rad_s/lin.wn_rad_s-1),100*(f.plant.delta/lin.delta-1),f.rms_residual_m,f.offset_v,rev,(int)st);
}
int main(int argc,char**argv){
  float a=atof(argv[1]), b=atof(argv[2]); unsigned bit=atoi(argv[3]), dur=atoi(argv[4]); double noise=atof(argv[5]);
  auto d=plant_sim::nonlinear_defaults();
  run("default",d,a,b,bit,dur,noise);
  auto c=d; c.coulomb_n=0; run("noFc",c,a,b,bit,dur,noise);
  c=d; c.leak_m3_per_s_pa=0; run("noleak",c,a,b,bit,dur,noise);
  c=d; c.spool_order=0; run("idealspool",c,a,b,bit,dur,noise);
  c=d; c.coulomb_n=0; c.leak_m3_per_s_pa=0; c.spool_order=0; run("allideal",c,a,b,bit,dur,noise);
}
