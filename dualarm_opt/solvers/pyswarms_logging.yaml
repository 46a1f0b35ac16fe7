# Read by pyswarms through LOG_CFG: an incremental configuration changes nothing,
# so pyswarms leaves the logging set-up of the caller alone and writes no report.log.
version: 1
incremental: true
