print "X $(is_os(lin))"
