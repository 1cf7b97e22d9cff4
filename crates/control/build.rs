//! Optional: Pinocchio's C++ RNEA and CRBA beside ours in the benches `rnea` and
//! `mass_matrix`. With `PINOCCHIO_PREFIX` set to a prefix holding Pinocchio's headers
//! (the `pin` wheel's `cmeel.prefix`, see benches/rnea.rs) and Eigen's found under
//! `EIGEN_INCLUDE` (default `/usr/include/eigen3`), the shim benches/pinocchio_shim/shim.cpp
//! is compiled and the benches get `cfg(pinocchio)`. Without it nothing is built and the
//! library never links C++.

use std::env;
use std::path::PathBuf;

fn main() {
    println!("cargo:rustc-check-cfg=cfg(pinocchio)");
    println!("cargo:rerun-if-env-changed=PINOCCHIO_PREFIX");
    println!("cargo:rerun-if-env-changed=EIGEN_INCLUDE");
    let Some(prefix) = env::var_os("PINOCCHIO_PREFIX") else {
        return;
    };
    let shim = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap()).join("../../benches/pinocchio_shim/shim.cpp");
    println!("cargo:rerun-if-changed={}", shim.display());
    let eigen = env::var_os("EIGEN_INCLUDE").unwrap_or_else(|| "/usr/include/eigen3".into());
    cc::Build::new()
        .cpp(true)
        .std("c++17")
        .opt_level(3)
        .define("NDEBUG", None)
        // The definitions Pinocchio's CMake target pinocchio_headers exports.
        .define("BOOST_MPL_LIMIT_LIST_SIZE", "30")
        .define("BOOST_MPL_LIMIT_VECTOR_SIZE", "30")
        .define("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None)
        .define("BOOST_FUSION_INVOKE_MAX_ARITY", "12")
        .include(PathBuf::from(&prefix).join("include"))
        .include(eigen)
        .warnings(false)
        .file(&shim)
        .compile("regrasp_pinocchio_shim");
    println!("cargo:rustc-cfg=pinocchio");
}
