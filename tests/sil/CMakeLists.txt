# sil tests
