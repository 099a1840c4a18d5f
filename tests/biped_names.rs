//! The checker's table of the biped's sensors and muscles (in `spinal-net`, which must not
//! depend on rapier) and the body's own (in `spinal-body`) are one list.

use std::collections::BTreeSet;

#[test]
fn checker_and_body_agree_on_the_biped_interface() {
    let body: BTreeSet<String> = spinal_body::sensor_names()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let net: BTreeSet<String> = spinal_net::biped_sensor_names().into_iter().collect();
    assert_eq!(net, body, "sensor names");
    let body: BTreeSet<String> = spinal_body::muscle_names().into_iter().collect();
    let net: BTreeSet<String> = spinal_net::biped_muscle_names().into_iter().collect();
    assert_eq!(net, body, "muscle names");
    assert_eq!(net.len(), 12);
}
