# SPDX-License-Identifier: GPL-3.0-or-later
# Used by tests/unit/test_ode_adaptive.c (test_matches_hairer_dopri5, and
# test_pi_beta_zero_i_controller for the lines with beta = 0): run `python3 ode_dopri5_ref.py`.
# Independent transcription of Hairer's DOPRI5 (dopri5.f: HINIT, DOPCOR step loop) in pure Python.
# beta = WORK(5) of DOPRI5 (default 0.04); beta = 0 is the plain I controller
# fac = 0.9*err^(-1/5), clamped to [0.2, 10], no growth after a rejection (SciPy's RK45 rule).
import math
def osc(x,y): return [y[1], -y[0]]
# the pulse problem of test_rejections_keep_state: y0' = exp(-((t-5)/0.01)^2), y1' = -y1
def pulse(x,y):
    u=(x-5.0)/1e-2
    return [1.0*math.exp(-u*u), -y[1]]
c2,c3,c4,c5=0.2,0.3,0.8,8/9
a21=0.2;a31=3/40;a32=9/40;a41=44/45;a42=-56/15;a43=32/9
a51=19372/6561;a52=-25360/2187;a53=64448/6561;a54=-212/729
a61=9017/3168;a62=-355/33;a63=46732/5247;a64=49/176;a65=-5103/18656
a71=35/384;a73=500/1113;a74=125/192;a75=-2187/6784;a76=11/84
e1=71/57600;e3=-71/16695;e4=71/1920;e5=-17253/339200;e6=22/525;e7=-1/40
def run(rtol,atol,xend,beta=0.04,f=osc,y0=(1.0,0.0)):
    n=len(y0);x=0.0;y=list(y0);k1=f(x,y);nfcn=1
    # HINIT
    dnf=sum((k1[i]/(atol+rtol*abs(y[i])))**2 for i in range(n))
    dny=sum((y[i]/(atol+rtol*abs(y[i])))**2 for i in range(n))
    h=1e-6 if (dnf<=1e-10 or dny<=1e-10) else math.sqrt(dny/dnf)*0.01
    y1=[y[i]+h*k1[i] for i in range(n)];f1=f(x+h,y1);nfcn+=1
    der2=math.sqrt(sum(((f1[i]-k1[i])/(atol+rtol*abs(y[i])))**2 for i in range(n)))/h
    der12=max(abs(der2),math.sqrt(dnf))
    h1=max(1e-6,abs(h)*1e-3) if der12<=1e-15 else (0.01/der12)**(1/5)
    h=min(100*abs(h),h1)
    expo1=0.2-beta*0.75;facold=1e-4;safe=0.9;facc1=5.0;facc2=0.1
    last=False;reject=False;nacc=0;nrej=0
    while True:
        if x+1.01*h-xend>0: h=xend-x;last=True
        k=[None]*8;k[1]=k1
        yt=[y[i]+h*a21*k1[i] for i in range(n)];k[2]=f(x+c2*h,yt)
        yt=[y[i]+h*(a31*k1[i]+a32*k[2][i]) for i in range(n)];k[3]=f(x+c3*h,yt)
        yt=[y[i]+h*(a41*k1[i]+a42*k[2][i]+a43*k[3][i]) for i in range(n)];k[4]=f(x+c4*h,yt)
        yt=[y[i]+h*(a51*k1[i]+a52*k[2][i]+a53*k[3][i]+a54*k[4][i]) for i in range(n)];k[5]=f(x+c5*h,yt)
        yt=[y[i]+h*(a61*k1[i]+a62*k[2][i]+a63*k[3][i]+a64*k[4][i]+a65*k[5][i]) for i in range(n)];k[6]=f(x+h,yt)
        y1=[y[i]+h*(a71*k1[i]+a73*k[3][i]+a74*k[4][i]+a75*k[5][i]+a76*k[6][i]) for i in range(n)];k[7]=f(x+h,y1)
        nfcn+=6
        err=0.0
        for i in range(n):
            sk=atol+rtol*max(abs(y[i]),abs(y1[i]))
            e=h*(e1*k1[i]+e3*k[3][i]+e4*k[4][i]+e5*k[5][i]+e6*k[6][i]+e7*k[7][i])
            err+=(e/sk)**2
        err=math.sqrt(err/n)
        fac11=err**expo1
        fac=fac11/facold**beta
        fac=max(facc2,min(facc1,fac/safe))
        hnew=h/fac
        if err<=1.0:
            facold=max(err,1e-4);nacc+=1
            k1=k[7];y=y1;x=x+h
            if last: break
            if reject: hnew=min(abs(hnew),abs(h))
            reject=False
        else:
            hnew=h/min(facc1,fac11/safe);reject=True
            if nacc>=1: nrej+=1
            last=False
        h=hnew
    return nacc,nrej,nfcn,y
def osc_err(y,xend): return max(abs(y[0]-math.cos(xend)),abs(y[1]+math.sin(xend)))
for r in [1e-5,1e-7,1e-9]:
    nacc,nrej,nfcn,y=run(r,r,20*math.pi)
    print(r, (nacc,nrej,nfcn,osc_err(y,20*math.pi)))
for r in [1e-5,1e-7,1e-9]:
    nacc,nrej,nfcn,y=run(r,r,20*math.pi,beta=0.0)
    print('beta 0 oscillator', r, nacc, nrej, nfcn, '%.9g' % osc_err(y,20*math.pi))
nacc,nrej,nfcn,y=run(1e-9,1e-12,10.0,beta=0.0,f=pulse,y0=(0.0,1.0))
print('beta 0 pulse 1e-9 1e-12', nacc, nrej, nfcn, '%.17g %.17g' % (y[0], y[1]))
