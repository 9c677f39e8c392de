set(TEST_LIBRARIES shatter shatter_render)
deal_ii_pickup_tests()
