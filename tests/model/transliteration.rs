//! An independent, literal transliteration of McCarty (1978), Appendix B: the subroutines
//! `F(T,Y,P)` for cord (FCORD, January 1978), warp (FWARP, February 1978) and fill
//! (15 November 1977), the functions `FSW` and `RLIM`, the routine `TBL2`, and a MADLOT-style
//! fourth order Runge-Kutta driver. It is written from the report's OCR text with the garbles
//! resolved as `docs/transcription.md` decides, statement by statement in the listings' order,
//! and compared bit for bit with the library's drop-test simulation.
//!
//! Conventions: every REAL is an f64; `A*B*C` and `A+B-C` are evaluated left to right as
//! FORTRAN does; `**0.5` is a run-time `powf(0.5)` (see [`real_power`]); `AMAX1`/`AMIN1` are
//! `if a > b {a} else {b}` and `if a < b {a} else {b}`. The DATA statements are copied below in
//! FORTRAN's column-major order and checked against `src/materials/*.json` by a separate test.

use madlot::Material;
use madlot::core::model::{HistoryPolicy, Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, RunConfig, TurnChoice};

// ---------------------------------------------------------------------------------------------
// FUNCTION FSW, FUNCTION RLIM, SUBROUTINE TBL2
// ---------------------------------------------------------------------------------------------

/// `FUNCTION FSW(A,B,C,D)`: `IF(A) 1,2,3`.
#[allow(clippy::float_cmp)]
fn fsw(a: f64, b: f64, c: f64, d: f64) -> f64 {
    if a < 0.0 {
        // 1 FSW=B
        b
    } else if a == 0.0 {
        // 2 FSW=C
        c
    } else {
        // 3 FSW=D
        d
    }
}

/// `FUNCTION RLIM(AA,BB,CC)`.
fn rlim(aa: f64, bb: f64, cc: f64) -> f64 {
    if aa < bb {
        return bb; // 10 RLIM=BB
    }
    if aa > cc {
        return cc; // 20 RLIM=CC
    }
    aa
}

/// FORTRAN `A**B` with a REAL exponent, as the run-time library's power routine computes it:
/// `powf`. The exponent goes through `black_box` because LLVM rewrites `x.powf(0.5)` with a
/// literal 0.5 into `x.sqrt()`, which is correctly rounded, while the libm `pow` (glibc) is
/// only within ~0.52 ulp and differs from `sqrt` in the last bit for some arguments
/// (see `sqrt_for_the_half_power_moves_only_the_last_bits_of_ftr`).
fn real_power(a: f64, b: f64) -> f64 {
    a.powf(std::hint::black_box(b))
}

/// `AMAX1(A,B)`.
fn amax1(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// `AMIN1(A,B)`.
fn amin1(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `SUBROUTINE TBL2(X,Y,Z,NX,NY,NDX,XO,YO,ZO,IER)`, `DIMENSION X(1),Y(1),Z(1)`.
/// Arrays are 1-based in the listing; `x[i-1]` stands for `X(I)`. `zo` and `ier` are the
/// output arguments (ZO is left untouched on the IER=2 exits, as in FORTRAN).
#[allow(clippy::too_many_arguments)]
fn tbl2(
    x: &[f64],
    y: &[f64],
    z: &[f64],
    nx: usize,
    ny: usize,
    ndx: usize,
    xo: f64,
    yo: f64,
    zo: &mut f64,
    ier: &mut i32,
) {
    let xx = |i: usize| x[i - 1];
    let yy = |j: usize| y[j - 1];
    let zz = |k: usize| z[k - 1];
    // IF(NX.GT.NDX) GO TO 12
    if nx > ndx {
        *ier = 2;
        return;
    }
    let mut i1: usize = 1;
    let mut goto5 = false;
    if xo < xx(1) {
        // GO TO 4
        *ier = 1;
        goto5 = true;
    } else if xo > xx(nx) {
        // GO TO 3
        i1 = nx - 1;
        *ier = 1;
        goto5 = true;
    }
    if !goto5 {
        *ier = 0;
        let mut i2 = nx;
        // 1 IF((I2-I1).LT.2) GO TO 5
        while i2 - i1 >= 2 {
            let i = (i1 + i2) / 2;
            if xo < xx(i) {
                i2 = i; // 2 I2=I
            } else {
                i1 = i;
            }
        }
    }
    // 5 J1=1
    let mut j1: usize = 1;
    let mut goto10 = false;
    if yo < yy(1) {
        // GO TO 9
        *ier = 1;
        goto10 = true;
    } else if yo > yy(ny) {
        // GO TO 8
        j1 = ny - 1;
        *ier = 1;
        goto10 = true;
    }
    if !goto10 {
        let mut j2 = ny;
        // 6 IF((J2-J1).LT.2) GO TO 10
        while j2 - j1 >= 2 {
            let j = (j1 + j2) / 2;
            if yo < yy(j) {
                j2 = j; // 7 J2=J
            } else {
                j1 = j;
            }
        }
    }
    // 10 DIV=(X(I1+1)-X(I1))*(Y(J1+1)-Y(J1))
    let div = (xx(i1 + 1) - xx(i1)) * (yy(j1 + 1) - yy(j1));
    // IF (DIV) 12,12,11
    if div <= 0.0 {
        *ier = 2;
        return;
    }
    // 11
    let i11 = (j1 - 1) * ndx + i1;
    let i12 = i11 + ndx;
    let x20 = xx(i1 + 1) - xo;
    let x01 = xo - xx(i1);
    *zo = ((yy(j1 + 1) - yo) * (x20 * zz(i11) + x01 * zz(i11 + 1))
        + (yo - yy(j1)) * (x20 * zz(i12) + x01 * zz(i12 + 1)))
        / div;
}

// ---------------------------------------------------------------------------------------------
// DATA statements (column-major, as FORTRAN DATA fills them), garbles resolved per
// docs/transcription.md
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Cord,
    Warp,
    Fill,
}

struct Data {
    tc: [f64; 6],
    fc: [f64; 3],
    /// CSR(6,3)
    csr: [f64; 18],
    dpa: [f64; 6],
    dpo: [f64; 6],
    /// DPC(5,3)
    dpc: [f64; 15],
    exa: [f64; 6],
    exo: [f64; 6],
    /// EXC(5,3)
    exc: [f64; 15],
    elrlc: [f64; 3],
    elrrc: [f64; 3],
    ratc: [f64; 3],
}

const TC_DATA: [f64; 6] = [0., 0.2, 0.5, 0.9, 1.8, 20.];
const CSR_DATA: [f64; 18] = [
    0., 0., 0., 0., 0., 0., //
    0.06779, 0.03510, 0.01870, 0.01010, 0.001919, 0.001919, //
    0.06779, 0.03510, 0.01870, 0.01010, 0.001919, 0.001919,
];

fn data(kind: Kind) -> Data {
    match kind {
        Kind::Cord => Data {
            tc: TC_DATA,
            fc: [0., 80., 1000.],
            csr: CSR_DATA,
            dpa: [0.0, 0.072, 0.272, 0.65359, 0.73397, 1.0],
            dpo: [0.67719, 15.140, 30.968, 17.945, 11.383, 0.0],
            dpc: [
                91.851, 218.90, 2.3375, -80.664, -71.635, //
                2778.2, -1013.6, -69.191, -148.32, 260.65, //
                -17555.0, 1574.1, -69.126, 1696.0, -603.77,
            ],
            exa: [0.0, 0.037226, 0.058852, 0.178888, 0.210448, 0.237515],
            exo: [0.0, 10.7213, 33.0281, 156.476, 205.580, 251.117],
            exc: [
                122.991, 756.471, 1133.19, 1216.87, 2107.30, //
                -3718.97, 20735.9, -3315.61, 4012.75, 24201.0, //
                218974., -370731., 20350.3, 213226., -1480210.,
            ],
            elrlc: [-0.0508, 0.2178, 3.5989],
            elrrc: [-0.0508, 0.2178, 3.5989],
            ratc: [-2.7208, 122.01, -272.36],
        },
        Kind::Warp => Data {
            tc: TC_DATA,
            fc: [0., 8., 100.],
            csr: CSR_DATA,
            dpa: [0.0, 0.31482, 0.48706, 0.61765, 0.78290, 1.0],
            dpo: [0.0, 10.434, 10.845, 9.7124, 8.0092, 0.9],
            dpc: [
                98.779, 3.8845, -4.4891, -7.7518, -23.057, //
                -324.06, 22.611, -71.229, 46.245, -138.86, //
                367.06, -181.61, 299.86, -373.35, 433.78,
            ],
            exa: [0.0, 0.03078, 0.06535, 0.12983, 0.14959, 0.19442],
            exo: [0.0, 8.3751, 13.594, 31.65, 38.846, 52.14],
            exc: [
                159.89, 243.76, 155.14, 341.18, 410.92, //
                8214.6, -5489.3, 2926.0, -40.606, 3570.1, //
                -148419., 81135., -15337., 60906., -136541.,
            ],
            elrlc: [0.3483, -4.057, 23.30],
            elrrc: [0.2415, -3.211, 19.62],
            ratc: [10.6, -26.3, 26.3],
        },
        Kind::Fill => Data {
            tc: TC_DATA,
            fc: [0., 8., 100.],
            csr: CSR_DATA,
            dpa: [0.0, 0.10988, 0.272, 0.472, 0.72286, 1.0],
            dpo: [0.11274, 7.2925, 10.6327, 9.8254, 4.9885, 0.0],
            dpc: [
                50.735, 55.465, 1.5762, -11.324, -23.955, //
                355.76, -312.71, -19.691, -44.812, -5.5366, //
                -2027.9, 602.47, -41.869, 52.188, 107.82,
            ],
            exa: [0.0, 0.056772, 0.091612, 0.13495, 0.22838, 0.25952],
            exo: [0.12309, 7.8117, 13.009, 20.059, 43.79, 51.75],
            exc: [
                23.12, 166., 146.95, 178.78, 368.94, //
                3418.1, -901.43, 354.67, 379.94, 1655.4, //
                -25362., 12017., 194.35, 4550.8, -170032.,
            ],
            elrlc: [-0.0337, 2.8651, -3.5577],
            elrrc: [-0.0511, 2.195, -1.928],
            ratc: [8.5708, -53.620, 139.04],
        },
    }
}

// ---------------------------------------------------------------------------------------------
// COMMON /INFO/ and the SAVEd locals
// ---------------------------------------------------------------------------------------------

/// `COMMON/INFO/EL,FTR,LO,M,WIDTH,ELM,KRL,KCR,KDP,ELM1,RMAXD2,EC,TF,TS,IMODE,DELOMAX`, plus the
/// subroutine's locals that keep their values between calls (TT, DEC, J1, J2).
struct Common {
    el: f64,
    ftr: f64,
    lo: f64,
    m: f64,
    width: f64,
    elm: f64,
    krl: f64,
    kcr: f64,
    kdp: f64,
    elm1: f64,
    rmaxd2: f64,
    ec: f64,
    tf: f64,
    ts: f64,
    delomax: f64,
    // SAVEd locals
    tt: f64,
    dec: f64,
    j1: i32,
    j2: i32,
    // not in the listing: the last ELR, kept only to compare the library's residual strain
    elr_out: f64,
    /// FORTRAN's `A**B` for a REAL exponent: a call of the run-time power routine.
    pow: fn(f64, f64) -> f64,
    kind: Kind,
    data: Data,
}

impl Common {
    /// The presets of Section IV.2.
    fn preset(kind: Kind, lo: f64, m: f64, width: f64) -> Common {
        Common {
            el: 0.0,
            ftr: 0.0,
            lo,
            m,
            width,
            elm: 0.0,
            krl: 1.0,
            kcr: 1.0,
            kdp: 1.0,
            elm1: 0.0,
            rmaxd2: 1.0E-6,
            ec: 0.0,
            tf: 0.0,
            ts: 0.0,
            delomax: 0.0,
            tt: 0.0,
            dec: 0.0,
            j1: 0,
            j2: 0,
            elr_out: 0.0,
            pow: real_power,
            kind,
            data: data(kind),
        }
    }
}

/// `SUBROUTINE F(T,Y,P)`: the three listings, with a switch where they differ.
#[allow(non_snake_case)]
fn f(c: &mut Common, t: f64, y: [f64; 3]) -> [f64; 3] {
    let kind = c.kind;
    let (EXA, EXO, EXC) = (c.data.exa, c.data.exo, c.data.exc);
    let (DPA, DPO, DPC) = (c.data.dpa, c.data.dpo, c.data.dpc);
    let (ELRLC, ELRRC, RATC) = (c.data.elrlc, c.data.elrrc, c.data.ratc);
    let (TC, FC, CSR) = (c.data.tc, c.data.fc, c.data.csr);
    // EXC(I,K) with DIMENSION EXC(5,3): element (I-1) + 5*(K-1)
    let exc = |i: usize, k: usize| EXC[(i - 1) + 5 * (k - 1)];
    let dpc = |i: usize, k: usize| DPC[(i - 1) + 5 * (k - 1)];
    let exa = |i: usize| EXA[i - 1];
    let exo = |i: usize| EXO[i - 1];
    let dpa = |i: usize| DPA[i - 1];
    let dpo = |i: usize| DPO[i - 1];
    let elrlc = |i: usize| ELRLC[i - 1];
    let elrrc = |i: usize| ELRRC[i - 1];
    let ratc = |i: usize| RATC[i - 1];
    // constants written into the statements, per listing
    let (g_elot, g_els, floor_rmaxd1) = match kind {
        Kind::Cord | Kind::Warp => (0.00001, 0.00001, 0.00001),
        Kind::Fill => (1.0E-6, 1.0E-6, 1.0E-6),
    };

    let vx = y[0]; // VX=Y(1)
    let x = y[1]; // X=Y(2)
    // CELONGATION
    c.ec = y[2]; // EC=Y(3)
    c.el = fsw(x / c.lo - 1.0, 0.0, 0.0, x / c.lo - 1.0);
    let elo = fsw(c.el - c.ec, 0.0, 0.0, c.el - c.ec);
    c.elm = amax1(elo, c.elm);
    c.elm1 = fsw(vx, amax1(elo, c.elm1), elo, elo);
    let (elrl, elrr) = match kind {
        Kind::Cord => (
            ((elrlc(3) * c.elm + elrlc(2)) * c.elm + elrlc(1)) * c.elm + 0.0018,
            ((elrrc(3) * c.elm + elrrc(2)) * c.elm + elrrc(1)) * c.elm + 0.0018,
        ),
        Kind::Warp | Kind::Fill => (
            ((elrlc(3) * c.elm + elrlc(2)) * c.elm + elrlc(1)) * c.elm,
            ((elrrc(3) * c.elm + elrrc(2)) * c.elm + elrrc(1)) * c.elm,
        ),
    };
    let tn = t; // TN=T
    c.ts = t - c.tf; // TS=T-TF
    let tss = fsw((c.ts / 0.3) - 1.0, c.ts / 0.3, 1.0, 1.0);
    let mut elr = elrl - tss * (elrl - elrr).abs();
    elr = rlim(c.krl * elr, 0.0, c.krl * elr);
    let mut elot = (elo - elr) * c.elm / (c.elm - elr + g_elot);
    let mut els = (c.elm1 - elo) / (c.elm1 - elr + g_els);
    els = fsw(els - 1.0, els, els, 1.0);
    els = fsw(els, 0.0, 0.0, els);
    let l = c.lo * (1. + elr);
    elot = rlim(elot, 0.0, elo);
    let delo = vx / c.lo;
    // IF(DELO.GT.7.0) STOP (cord; 5.0 fabric): not reached in these tests, checked below
    assert!(
        delo <= if kind == Kind::Cord { 7.0 } else { 5.0 },
        "MODEL STRAIN RATE RANGE EXCEEDED"
    );
    c.delomax = amax1(delo, c.delomax);
    let rmaxd1 = fsw(delo, delo, floor_rmaxd1, floor_rmaxd1);
    c.rmaxd2 = fsw(delo, amin1(rmaxd1, c.rmaxd2), 0.00001, 0.00001);
    // C SPRING FORCE
    let mut i = 1;
    let mut found = false;
    for ii in 1..=5 {
        // DO 1 I=1,5
        if exa(ii) <= elo && elo < exa(ii + 1) {
            i = ii;
            found = true; // GO TO 10
            break;
        }
    }
    if !found {
        c.j2 += 1; // J2=J2+1; PRINT 100 once
        i = 5; // 11 I=5
    }
    // 10 CONTINUE
    let mut d = elo - exa(i);
    let fso = ((exc(i, 3) * d + exc(i, 2)) * d + exc(i, 1)) * d + exo(i) - exo(1);
    let mut i = 1;
    let mut found = false;
    for ii in 1..=5 {
        // DO 2 I=1,5
        if exa(ii) <= elot && elot < exa(ii + 1) {
            i = ii;
            found = true; // GO TO 20
            break;
        }
    }
    if !found {
        c.j1 += 1; // J1=J1+1; PRINT 200 once
        i = 5; // 21 I=5
    }
    // 20 CONTINUE
    d = elot - exa(i);
    let fsr = ((exc(i, 3) * d + exc(i, 2)) * d + exc(i, 1)) * d + exo(i) - exo(1);
    let fsol = rlim(fso, 0., fso);
    let fsrl = rlim(fsr, 0., fsr);
    let fs2 = fsw(elo - c.elm, fsrl, fsol, fsol);
    let fs1 = fsw(elo - elr, 0.0, 0.0, fs2);
    let fs = fs1;
    let ratio = ((ratc(3) * c.elm1 + ratc(2)) * c.elm1 + ratc(1)) * c.elm1;
    let mut i = 1;
    let mut found = false;
    for ii in 1..=5 {
        // DO 4 I=1,5
        if dpa(ii) <= els && els < dpa(ii + 1) {
            i = ii;
            found = true; // GO TO 30
            break;
        }
    }
    if !found {
        i = 5;
    }
    // 30 CONTINUE
    d = els - dpa(i);
    let fd4 = ((dpc(i, 3) * d + dpc(i, 2)) * d + dpc(i, 1)) * d + dpo(i);
    let vsfd = match kind {
        Kind::Cord => {
            let vsfdm = 0.1775;
            0.90 + vsfdm * c.delomax
        }
        Kind::Warp => ((0.013 * c.delomax - 0.148) * c.delomax + 0.619) * c.delomax,
        Kind::Fill => {
            let vsfdm = fsw(c.elm - 0.10, 0., 0., c.elm - 0.10);
            0.53 + 0.24 * (vsfdm / 0.10) + 0.154 * c.delomax
        }
    };
    let mut fd3 = fd4 * ratio * c.kdp * vsfd * (c.elm1 - elr) / (c.elm - elr + 1.0E-6);
    fd3 = fsw(fd3, 0., 0., fd3);
    fd3 = fsw(fd3 - fs, fd3, fd3, fs);
    let fd1 = fsw(vx, fd3, 0., 0.);
    let fd2 = fsw(l - x, fd1, 0.0, 0.0);
    let fd = match kind {
        Kind::Cord | Kind::Warp => fsw(c.m * 32.155 - c.ftr, fd2, fd2, ((c.pow)(delo / c.rmaxd2, 0.5)) * fd2),
        Kind::Fill => fsw(c.m * 32.155 - c.ftr, fd2, fd2, (delo / c.rmaxd2) * fd2),
    };
    // CTOTAL FORCE
    let ft = fs - fd;
    c.ftr = ft * c.width;
    // C FIND CURRENT CREEP STRAIN RATE
    let ny = 6;
    let nx = 3;
    let ndx = ny;
    c.tf = fsw(c.ftr, c.tf, c.tf, c.tf + tn - c.tt);
    c.tt = t;
    if c.tf <= TC[5] {
        // IF(TF.GT.TC(6)) GO TO 3
        let mut ier = 0;
        tbl2(&TC, &FC, &CSR, ny, nx, ndx, c.tf, ft, &mut c.dec, &mut ier);
    }
    // C EQUATION OF MOTION
    // 3 P(1)=AX=32.155-FTR/M
    let p1 = 32.155 - c.ftr / c.m;
    let p2 = y[0];
    if ft <= 0.0 {
        c.dec = 0.0;
    }
    if c.tf > TC[5] {
        c.dec = 0.0;
    }
    let p3 = match kind {
        Kind::Cord => c.dec * c.kcr * 1.8,
        Kind::Warp | Kind::Fill => c.dec * c.kcr,
    };
    c.elr_out = elr;
    [p1, p2, p3]
}

// ---------------------------------------------------------------------------------------------
// MADLOT: fixed-step RK4 on y = (VX, X, EC)
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
struct Rec {
    t: f64,
    el: f64,
    ftr: f64,
    vx: f64,
    ec: f64,
    elr: f64,
}

#[allow(clippy::too_many_arguments)]
fn madlot(kind: Kind, lo: f64, h: f64, m: f64, width: f64, dt: f64, n: usize, pow: fn(f64, f64) -> f64) -> Vec<Rec> {
    let mut c = Common::preset(kind, lo, m, width);
    c.pow = pow;
    let v0 = (2.0 * 32.155 * h).sqrt();
    let mut y = [v0, lo, 0.0];
    let mut t = 0.0;
    let mut k1 = f(&mut c, t, y);
    let mut out = Vec::with_capacity(n + 1);
    out.push(Rec {
        t,
        el: c.el,
        ftr: c.ftr,
        vx: y[0],
        ec: y[2],
        elr: c.elr_out,
    });
    for i in 1..=n {
        let mut y2 = [0.0; 3];
        for j in 0..3 {
            y2[j] = y[j] + (dt / 2.0) * k1[j];
        }
        let k2 = f(&mut c, t + dt / 2.0, y2);
        let mut y3 = [0.0; 3];
        for j in 0..3 {
            y3[j] = y[j] + (dt / 2.0) * k2[j];
        }
        let k3 = f(&mut c, t + dt / 2.0, y3);
        let mut y4 = [0.0; 3];
        for j in 0..3 {
            y4[j] = y[j] + dt * k3[j];
        }
        let k4 = f(&mut c, t + dt, y4);
        for j in 0..3 {
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        t = i as f64 * dt;
        k1 = f(&mut c, t, y);
        out.push(Rec {
            t,
            el: c.el,
            ftr: c.ftr,
            vx: y[0],
            ec: y[2],
            elr: c.elr_out,
        });
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Comparison with the library
// ---------------------------------------------------------------------------------------------

const DURATION: f64 = 0.5;
const DT: f64 = 1e-5;
const FABRIC_WIDTH: f64 = 2.17;

fn name(kind: Kind) -> &'static str {
    match kind {
        Kind::Cord => "cord",
        Kind::Warp => "warp",
        Kind::Fill => "fill",
    }
}

/// The first difference of a quantity, if any: (step, mine, library's).
type Diff = Option<(usize, f64, f64)>;

struct Comparison {
    steps: usize,
    el: Diff,
    ftr: Diff,
    vx: Diff,
    ec: Diff,
    elr: Diff,
    time: Diff,
    /// max |FTR(transliteration) - FTR(library)| over the run, lbf
    max_ftr_diff: f64,
}

fn compare(kind: Kind, lo: f64, h: f64, m: f64, pow: fn(f64, f64) -> f64) -> Comparison {
    let width = if kind == Kind::Cord { 1.0 } else { FABRIC_WIDTH };
    let material = Material::builtin(name(kind)).unwrap();
    let model = Model::new(material, Sample { length: lo, width }, Options::default());
    let cfg = RunConfig {
        duration: DURATION,
        dt: DT,
        policy: HistoryPolicy::Faithful,
        turn: TurnChoice::Acceleration,
        every: 1,
    };
    let run = droptest::run(&model, &DropTest::free_drop(m, h), &cfg);
    let n = (DURATION / DT).round() as usize;
    assert_eq!(
        run.series.len(),
        n + 1,
        "{}: one point per step including t = 0",
        name(kind)
    );
    let mine = madlot(kind, lo, h, m, width, DT, n, pow);

    // not vacuous: a real load peak, then at least one unloading (velocity < 0), and a return
    let peak = mine.iter().map(|r| r.ftr).fold(f64::MIN, f64::max);
    assert!(peak > 0.0, "{}: no load", name(kind));
    let first_unload = mine.iter().position(|r| r.vx < 0.0).expect("never unloads");
    assert!(
        mine[first_unload..].iter().any(|r| r.ftr <= 0.0 || r.vx > 0.0),
        "{}: never leaves the first unloading",
        name(kind)
    );
    assert!(run.peak_load_lbf > 0.0 && run.peak_strain > 0.0);
    // ... and more: a rebound (VX changes sign at least twice: loading, unloading, reloading or
    // free flight), unloading steps under load (where FD, the hysteresis, acts), creep through
    // TBL2 and a residual strain ELR
    let reversals = mine.windows(2).filter(|w| (w[0].vx < 0.0) != (w[1].vx < 0.0)).count();
    assert!(reversals >= 2, "{}: VX changes sign {reversals} times", name(kind));
    let unloading = mine.iter().filter(|r| r.vx < 0.0 && r.ftr > 0.0).count();
    assert!(
        unloading > 1000,
        "{}: only {unloading} steps unload under load",
        name(kind)
    );
    assert!(
        mine[n].ec > 0.0 && mine[n].elr > 0.0,
        "{}: no creep or no residual strain",
        name(kind)
    );

    let first = |get: &dyn Fn(usize) -> (f64, f64)| -> Diff {
        (0..=n).find_map(|i| {
            let (a, b) = get(i);
            (a.to_bits() != b.to_bits()).then_some((i, a, b))
        })
    };
    let s = &run.series;
    Comparison {
        steps: n,
        el: first(&|i| (mine[i].el, s[i].strain)),
        ftr: first(&|i| (mine[i].ftr, s[i].load_lbf)),
        vx: first(&|i| (mine[i].vx, s[i].velocity_ftps)),
        ec: first(&|i| (mine[i].ec, s[i].creep_strain)),
        elr: first(&|i| (mine[i].elr, s[i].residual_strain)),
        time: first(&|i| (mine[i].t, s[i].time_s)),
        max_ftr_diff: (0..=n).map(|i| (mine[i].ftr - s[i].load_lbf).abs()).fold(0.0, f64::max),
    }
}

fn assert_bits(kind: Kind, lo: f64, h: f64, m: f64) {
    let c = compare(kind, lo, h, m, real_power);
    let label = format!(
        "{} LO {lo} ft, h {h} ft, M {m} slug ({} steps of {DT} s)",
        name(kind),
        c.steps
    );
    let show = |what: &str, d: Diff| match d {
        None => String::new(),
        Some((i, a, b)) => format!(
            "\n  {what}: first differs at step {i} (t = {:e} s): transliteration {a:e} ({:#018x}), library {b:e} ({:#018x})",
            i as f64 * DT,
            a.to_bits(),
            b.to_bits()
        ),
    };
    let report = [
        show("time", c.time),
        show("EL (strain)", c.el),
        show("FTR (load)", c.ftr),
        show("VX (velocity)", c.vx),
        show("EC (creep strain)", c.ec),
        show("ELR (residual strain)", c.elr),
    ]
    .concat();
    assert!(
        report.is_empty(),
        "{label}: the library does not reproduce the literal Appendix B listing bit for bit:{report}"
    );
}

// Table 2 drop tests. Cord width 1 (loads in lbf); fabric width 2.17 in.

#[test]
fn cord_3_28ft_h2_86_m0_274_bit_for_bit() {
    assert_bits(Kind::Cord, 3.28, 2.86, 0.274);
}

#[test]
fn cord_3_31ft_h0_35_m0_052_bit_for_bit() {
    assert_bits(Kind::Cord, 3.31, 0.35, 0.052);
}

#[test]
fn warp_2_72ft_h0_22_m0_943_bit_for_bit() {
    assert_bits(Kind::Warp, 2.72, 0.22, 0.943);
}

#[test]
fn warp_2_69ft_h2_70_m0_279_bit_for_bit() {
    assert_bits(Kind::Warp, 2.69, 2.70, 0.279);
}

#[test]
fn fill_2_71ft_h2_71_m0_166_bit_for_bit() {
    assert_bits(Kind::Fill, 2.71, 2.71, 0.166);
}

#[test]
fn fill_2_72ft_h0_22_m0_501_bit_for_bit() {
    assert_bits(Kind::Fill, 2.72, 0.22, 0.501);
}

/// The finding behind [`real_power`]: written as `sqrt` (what LLVM makes of a literal
/// `powf(0.5)`), the cord and warp continuous-loading term `((DELO/RMAXD2)**0.5)*FD2` may be
/// rounded differently from the library's run-time `powf` (glibc's differs for some
/// arguments; another libm may not differ at all). What matters holds on any libm: FTR stays
/// within rounding of the listing's form (FT = FS - FD cancels, so one ulp of FD is ~100 ulp of
/// FTR), and the state (EL, VX, EC, ELR) does not move. FORTRAN's `**0.5` with a REAL exponent
/// calls the run-time power routine, whose rounding the listing does not fix; `real_power`
/// mimics that call, and with it everything agrees bit for bit.
#[test]
fn sqrt_for_the_half_power_moves_at_most_the_last_bits_of_ftr() {
    fn sqrt_half(a: f64, _b: f64) -> f64 {
        a.sqrt()
    }
    for (kind, lo, h, m) in [(Kind::Cord, 3.31, 0.35, 0.052), (Kind::Warp, 2.72, 0.22, 0.943)] {
        let c = compare(kind, lo, h, m, sqrt_half);
        let n = name(kind);
        assert!(
            c.el.is_none() && c.vx.is_none() && c.ec.is_none() && c.elr.is_none(),
            "{n}: the state moved"
        );
        assert!(c.max_ftr_diff < 1e-12, "{n}: FTR differs by {:e} lbf", c.max_ftr_diff);
    }
    // fill has no half power: sqrt or not, it is the same computation
    let c = compare(Kind::Fill, 2.72, 0.22, 0.501, sqrt_half);
    assert!(c.ftr.is_none() && c.el.is_none());
}

// ---------------------------------------------------------------------------------------------
// The DATA copied above are the numbers of src/materials/*.json
// ---------------------------------------------------------------------------------------------

fn nums(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A JSON table with one `[C1,C2,C3]` row per piece, read as FORTRAN's column-major DATA.
fn column_major(v: &serde_json::Value) -> Vec<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(nums).collect();
    let mut out = Vec::new();
    for k in 0..rows[0].len() {
        for row in &rows {
            out.push(row[k]);
        }
    }
    out
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn data_statements_match_the_material_files() {
    for (kind, text) in [
        (Kind::Cord, include_str!("../../src/materials/cord.json")),
        (Kind::Warp, include_str!("../../src/materials/warp.json")),
        (Kind::Fill, include_str!("../../src/materials/fill.json")),
    ] {
        let j: serde_json::Value = serde_json::from_str(text).unwrap();
        let d = data(kind);
        let n = name(kind);
        let pairs: [(&str, Vec<f64>, &[f64]); 12] = [
            ("EXA", nums(&j["loading"]["knots"]), &d.exa),
            ("EXO", nums(&j["loading"]["values"]), &d.exo),
            ("EXC", column_major(&j["loading"]["coefficients"]), &d.exc),
            ("DPA", nums(&j["unloading"]["knots"]), &d.dpa),
            ("DPO", nums(&j["unloading"]["values"]), &d.dpo),
            ("DPC", column_major(&j["unloading"]["coefficients"]), &d.dpc),
            ("TC", nums(&j["creep"]["times"]), &d.tc),
            ("FC", nums(&j["creep"]["loads"]), &d.fc),
            // rates: one row per load = one FORTRAN column of CSR(6,3)
            (
                "CSR",
                j["creep"]["rates"].as_array().unwrap().iter().flat_map(nums).collect(),
                &d.csr,
            ),
            ("ELRLC", nums(&j["residual_strain"]["upper"]), &d.elrlc),
            ("ELRRC", nums(&j["residual_strain"]["lower"]), &d.elrrc),
            ("RATC", nums(&j["ratio"]), &d.ratc),
        ];
        for (what, json, mine) in pairs {
            assert_eq!(bits(&json), bits(mine), "{n}: DATA {what} differs from {n}.json");
        }
        // the constants written into the statements
        let g = &j["guards"];
        let (gl, gs, r1) = if kind == Kind::Fill {
            (1.0E-6, 1.0E-6, 1.0E-6)
        } else {
            (0.00001, 0.00001, 0.00001)
        };
        assert_eq!(g["elot"].as_f64(), Some(gl), "{n}: ELOT guard");
        assert_eq!(g["els"].as_f64(), Some(gs), "{n}: ELS guard");
        assert_eq!(g["rmaxd1"].as_f64(), Some(r1), "{n}: RMAXD1 floor");
        assert_eq!(g["rmaxd2"].as_f64(), Some(0.00001), "{n}: RMAXD2 floor");
        assert_eq!(g["fd3"].as_f64(), Some(1.0E-6), "{n}: FD3 guard");
        let rate_factor = if kind == Kind::Cord { 1.8 } else { 1.0 };
        assert_eq!(
            j["creep"]["rate_factor"].as_f64(),
            Some(rate_factor),
            "{n}: P(3) factor"
        );
        let offset = if kind == Kind::Cord { 0.0018 } else { 0.0 };
        assert_eq!(
            j["residual_strain"]["offset"].as_f64(),
            Some(offset),
            "{n}: ELRL/ELRR offset"
        );
        let exponent = if kind == Kind::Fill { 1.0 } else { 0.5 };
        assert_eq!(
            j["unloading_rate_exponent"].as_f64(),
            Some(exponent),
            "{n}: DELO/RMAXD2 exponent"
        );
    }
}

/// TBL2 as transliterated: inside the table it is bilinear, and at the knots it returns CSR.
#[test]
fn tbl2_reproduces_the_creep_table_at_its_knots() {
    let d = data(Kind::Warp);
    for i in 1..=6 {
        for jj in 1..=3 {
            let mut z = f64::NAN;
            let mut ier = -1;
            tbl2(
                &d.tc,
                &d.fc,
                &d.csr,
                6,
                3,
                6,
                d.tc[i - 1],
                d.fc[jj - 1],
                &mut z,
                &mut ier,
            );
            assert_eq!(ier, 0);
            let want = d.csr[(i - 1) + 6 * (jj - 1)];
            assert!((z - want).abs() <= 1e-15, "TBL2 at TC({i}), FC({jj}): {z} vs {want}");
        }
    }
}
