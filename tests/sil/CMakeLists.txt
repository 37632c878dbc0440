# SIL tier: the firmware loop closed around the plant simulator.
aquaservo_add_test(test_closed_loop LABELS sil SOURCES test_closed_loop.cc LIBS aquaservo_sim)
aquaservo_add_test(test_reference LABELS sil SOURCES test_reference.cc LIBS aquaservo_sim)
aquaservo_add_test(test_golden LABELS sil SOURCES test_golden.cc LIBS aquaservo_sim)
aquaservo_add_test(test_csv_roundtrip LABELS sil SOURCES test_csv_roundtrip.cc LIBS aquaservo_sim)
aquaservo_add_test(test_noise_loop LABELS sil SOURCES test_noise_loop.cc LIBS aquaservo_sim)
aquaservo_add_test(test_motion_sil LABELS sil SOURCES test_motion_sil.cc LIBS aquaservo_sim)
aquaservo_add_test(test_fault_campaign LABELS sil SOURCES test_fault_campaign.cc LIBS aquaservo_sim)
aquaservo_add_test(test_no_false_alarm LABELS sil SOURCES test_no_false_alarm.cc LIBS aquaservo_sim)
