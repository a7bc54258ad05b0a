"""What each part of Chrono's M113 puts on its chassis, from m113_diag's NAME_diag.csv (README.md):

    python3 analyze.py NAME_diag.csv [T0]        # the window from t = T0 s (default 6)

Prints the force closure (the parts' vertical forces against the chassis's m·(a − g)), per road
wheel its mean height, sinkage into the shoe stack, contact load and their ratio, and each part's
vertical force r.m.s. in the shoe-passing band (15-21 Hz at 10 km/h) and in 2-10 Hz. numpy, scipy.
"""
import numpy as np, scipy.signal as sg, sys, csv
f=sys.argv[1]; t0=float(sys.argv[2]) if len(sys.argv)>2 else 6.0
names=next(csv.reader(open(f)))
d=np.loadtxt(f,delimiter=',',skiprows=1)
c={n:d[:,i] for i,n in enumerate(names)}
t=c['t']; m=t>=t0; fs=1000
# m: wheel centre over level ground on undeformed contacts, road wheel 0.305 + shoe 0.06
RESTING_CENTRE = 0.365
def bp(x,lo,hi): return sg.sosfiltfilt(sg.butter(4,[lo,hi],btype='band',fs=fs,output='sos'),x)
W=[f'w{s}{i}' for s in 'LR' for i in range(1,6)]
tot=sum(c[w+'_fz'] for w in W)+c['sprL_fz']+c['sprR_fz']+c['idlL_fz']+c['idlR_fz']
print('force closure: chassis fz mean %.0f, sum of parts %.0f, rms diff %.1f'%(c['chassis_fz'][m].mean(), tot[m].mean(), (c['chassis_fz']-tot)[m].std()))
print('%-6s %8s %8s %8s %8s %8s %8s | %8s %8s %8s %8s %8s'%('part','zrel','zw','sink mm','fc','fc/sink','fz mean','fz 15-21','zrel15-21 mm','fz 2-10','zw15-21 mm','fc 15-21'))
for w in W:
    sink=RESTING_CENTRE-c[w+'_zw'][m].mean()
    print('%-6s %8.4f %8.4f %8.1f %8.0f %8.3g %8.0f | %8.0f %8.3f %8.0f %8.3f %8.0f'%(w,c[w+'_zrel'][m].mean(),c[w+'_zw'][m].mean(),1e3*sink,c[w+'_fc'][m].mean(),c[w+'_fc'][m].mean()/sink,c[w+'_fz'][m].mean(),bp(c[w+'_fz'],15,21)[m].std(),1e3*bp(c[w+'_zrel'],15,21)[m].std(),bp(c[w+'_fz'],2,10)[m].std(),1e3*bp(c[w+'_zw'],15,21)[m].std(),bp(c[w+'_fc'],15,21)[m].std()))
for p in ['sprL','sprR','idlL','idlR']:
    print('%-6s fx mean %8.0f fz mean %8.0f | fz 15-21 %8.0f fx 15-21 %8.0f'%(p,c[p+'_fx'][m].mean(),c[p+'_fz'][m].mean(),bp(c[p+'_fz'],15,21)[m].std(),bp(c[p+'_fx'],15,21)[m].std()))
print('tensioner L %.0f R %.0f, 15-21 rms %.0f'%(c['tenL'][m].mean(),c['tenR'][m].mean(),bp(c['tenL'],15,21)[m].std()))
print('chassis fz 15-21 rms %.0f, stations sum %.0f, sprockets %.0f, idlers %.0f'%(bp(c['chassis_fz'],15,21)[m].std(), bp(sum(c[w+'_fz'] for w in W),15,21)[m].std(), bp(c['sprL_fz']+c['sprR_fz'],15,21)[m].std(), bp(c['idlL_fz']+c['idlR_fz'],15,21)[m].std()))
