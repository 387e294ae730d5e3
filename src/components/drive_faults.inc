/* drive_faults.inc - the drive's injected sensor and supply faults, listed once. Included
 * by drive.c into the tables of the faults: section (offsets in ddh_faults_par) and of the
 * drive component (offsets in ddh_drive): OFF(field) and PR(...) are defined there. */
    PR(encoder_dropout, "encoder_dropout", "s", "s", NAN, 0, 1e7, OPT,
       "the motor encoder's count freezes at this time"),
    PR(pressure_stuck, "pressure_stuck", "s", "s", NAN, 0, 1e7, OPT,
       "a pressure transducer's reading freezes at this time"),
    {"stuck_sensor", P_CHOICE, OFF(stuck_sensor), "", "cap|rod|low|drain", 0, 0, 0, 0,
     "which transducer freezes"},
    PR(power_loss, "power_loss", "s", "s", NAN, 0, 1e7, OPT,
       "the DC-bus supply fails at this time: no torque, the holding valve de-energizes"),
