use dynstab::aircraft::Aircraft;
use dynstab::linear::*;
use dynstab::trim::TrimTarget;
#[test]
fn explore() {
    for name in ["navion", "seed2-fighter"] {
        let mut ac = Aircraft::load_named_or_file(name).unwrap();
        if std::env::var("NOCLQ").is_ok() { ac.aero.CL_q = 0.0; }
        let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
        println!("{name} alpha0 {} A_long {} A_lat {}", lin.trim.alpha, lin.longitudinal.a, lin.lateral.a);
        let jac = jacobian_6dof(&ac, ac.aero, &lin.trim).unwrap();
        let jl = jac.longitudinal().unwrap();
        let jt = jac.lateral().unwrap();
        println!("disc long A {:e} B {:e}", linearize::relative_discrepancy(&jl.a, &lin.longitudinal.a, 1e-6), linearize::relative_discrepancy(&jl.b, &lin.longitudinal.b, 1e-6));
        println!("disc lat A {:e} B {:e}", linearize::relative_discrepancy(&jt.a, &lin.lateral.a, 1e-6), linearize::relative_discrepancy(&jt.b, &lin.lateral.b, 1e-6));
        println!("coupling {:e}", jac.coupling());
        let an = analyse(&lin).unwrap();
        for m in &an.modes { println!("{:?} {:?} wn {:?} z {:?} tc {:?}", m.name, m.eigenvalues, m.natural_frequency_rad_s, m.damping_ratio, m.time_constant_s); }
        for a in &an.approximations { println!("approx {:?} {:?} {:?} {:?} {:?}", a.mode, a.natural_frequency_rad_s, a.damping_ratio, a.frequency_error, a.damping_error); }
        println!("{:?}", lin.derivatives);
    }
}
