# Tests: unit (math), sil (closed loop), contract (backends).
