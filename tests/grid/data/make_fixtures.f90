! Writes the Plot3D fixtures of test_plot3d.cpp with a Fortran compiler, so the
! reader is checked against files it did not write itself. The 2 x 3 x 2 grid
! has x = 1 + i + j/4, y = 2j - k/8, z = k/2 + i/16 (zero-based i, j, k), all
! exact in float32. Regenerate with:
!   gfortran make_fixtures.f90 -o make_fixtures && ./make_fixtures
program make_fixtures
  implicit none
  integer, parameter :: ni = 2, nj = 3, nk = 2
  real(8) :: x(ni, nj, nk), y(ni, nj, nk), z(ni, nj, nk)
  integer :: i, j, k

  do k = 1, nk
    do j = 1, nj
      do i = 1, ni
        x(i, j, k) = 1d0 + (i - 1) + (j - 1) / 4d0
        y(i, j, k) = 2d0 * (j - 1) - (k - 1) / 8d0
        z(i, j, k) = (k - 1) / 2d0 + (i - 1) / 16d0
      end do
    end do
  end do

  ! Sequential unformatted: every WRITE is one record framed by 4-byte markers.
  open(10, file='fortran_records_le_f64_count.x', form='unformatted', access='sequential', &
       convert='little_endian', status='replace')
  write(10) 1
  write(10) ni, nj, nk
  write(10) x, y, z
  close(10)

  open(10, file='fortran_records_be_f32.x', form='unformatted', access='sequential', &
       convert='big_endian', status='replace')
  write(10) ni, nj, nk
  write(10) real(x, 4), real(y, 4), real(z, 4)
  close(10)

  open(10, file='fortran_stream_be_f64_count.x', form='unformatted', access='stream', &
       convert='big_endian', status='replace')
  write(10) 1
  write(10) ni, nj, nk
  write(10) x, y, z
  close(10)

  ! Formatted with D exponents, three values a line, no block count.
  open(10, file='fortran_ascii_d_exponent.x', form='formatted', status='replace')
  write(10, *) ni, nj, nk
  write(10, '(3D24.16)') x, y, z
  close(10)
end program make_fixtures
